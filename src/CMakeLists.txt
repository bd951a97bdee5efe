# Every area lives in its own folder with a CMakeLists.txt that adds its sources to `lpvimo`
# (and links PCL or OpenCV privately where that area needs them).
set(LPVIMO_AREAS core io imu lidar polarization vision aiding backend sim eval)
foreach(area IN LISTS LPVIMO_AREAS)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()
