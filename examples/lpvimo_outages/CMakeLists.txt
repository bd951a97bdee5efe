add_executable(lpvimo_outages main.cpp outage_plan.cpp)
target_link_libraries(lpvimo_outages PRIVATE lpvimo::lpvimo CLI11::CLI11)
lpvimo_target_warnings(lpvimo_outages)
