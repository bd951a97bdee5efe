add_executable(lpvimo_magcal main.cpp)
target_link_libraries(lpvimo_magcal PRIVATE lpvimo::lpvimo CLI11::CLI11)
lpvimo_target_warnings(lpvimo_magcal)
