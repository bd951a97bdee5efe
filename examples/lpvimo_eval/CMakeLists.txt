add_executable(lpvimo_eval main.cpp)
target_link_libraries(lpvimo_eval PRIVATE lpvimo::lpvimo CLI11::CLI11)
lpvimo_target_warnings(lpvimo_eval)
