add_executable(lpvimo_magzones main.cpp)
target_link_libraries(lpvimo_magzones PRIVATE lpvimo::lpvimo CLI11::CLI11)
lpvimo_target_warnings(lpvimo_magzones)
