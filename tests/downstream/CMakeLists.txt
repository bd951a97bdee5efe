# The minimal project users copy to link lpvimo.
cmake_minimum_required(VERSION 3.16)
project(lpvimo_downstream LANGUAGES CXX)
find_package(lpvimo CONFIG REQUIRED)
add_executable(downstream_example main.cpp)
target_link_libraries(downstream_example PRIVATE lpvimo::lpvimo)
