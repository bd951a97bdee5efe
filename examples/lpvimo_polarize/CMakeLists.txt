add_executable(lpvimo_polarize main.cpp)
target_link_libraries(lpvimo_polarize PRIVATE lpvimo::lpvimo CLI11::CLI11 ${OpenCV_LIBS})
lpvimo_target_warnings(lpvimo_polarize)
