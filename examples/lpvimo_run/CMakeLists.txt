add_executable(lpvimo_run main.cpp run_outputs.cpp)
    target_link_libraries(lpvimo_run PRIVATE lpvimo::lpvimo CLI11::CLI11)
        lpvimo_target_warnings(lpvimo_run)
