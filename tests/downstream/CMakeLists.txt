# The minimal project users copy to link lpvimo.
cmake_minimum_required(VERSION 3.16)
project(lpvimo_downstream LANGUAGES CXX)
find_package(lpvimo CONFIG REQUIRED)
add_executable(downstream_example main.cpp)
target_link_libraries(downstream_example PRIVATE lpvimo::lpvimo)
# The installed presets, for EstimatorConfig::load_file.
target_compile_definitions(downstream_example PRIVATE LPVIMO_PRESETS_DIR="${lpvimo_PRESETS_DIR}")
