# Example runners: one folder each (examples/lpvimo_<name>/) with its own CMakeLists.txt.
find_package(CLI11 REQUIRED)
file(GLOB LPVIMO_EXAMPLE_DIRS LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/lpvimo_*)
foreach(dir IN LISTS LPVIMO_EXAMPLE_DIRS)
  if(EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
