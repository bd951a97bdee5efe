add_executable(lpvimo_register main.cpp)
target_link_libraries(lpvimo_register PRIVATE lpvimo::lpvimo CLI11::CLI11)
lpvimo_target_warnings(lpvimo_register)
