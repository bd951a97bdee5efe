add_executable(lpvimo_sim main.cpp scene_pictures.cpp scene_statistics.cpp)
target_link_libraries(lpvimo_sim PRIVATE lpvimo::lpvimo CLI11::CLI11 ${OpenCV_LIBS})
lpvimo_target_warnings(lpvimo_sim)
