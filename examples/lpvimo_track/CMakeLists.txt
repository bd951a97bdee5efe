add_executable(lpvimo_track main.cpp)
target_link_libraries(lpvimo_track PRIVATE lpvimo::lpvimo CLI11::CLI11)
lpvimo_target_warnings(lpvimo_track)
