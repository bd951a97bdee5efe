cmake_minimum_required(VERSION 3.16)
project(lpvimo VERSION 0.1.0 LANGUAGES CXX)

# Warnings, default build type, tests and install rules only when we are the top-level project
# (a consumer that add_subdirectory()s us gets none of our policy).
set(LPVIMO_MASTER_PROJECT OFF)
if(CMAKE_CURRENT_SOURCE_DIR STREQUAL CMAKE_SOURCE_DIR)
  set(LPVIMO_MASTER_PROJECT ON)
endif()

option(BUILD_SHARED_LIBS "Build lpvimo as a shared library" ON)
option(LPVIMO_BUILD_TESTS "Build the GoogleTest suite" ${LPVIMO_MASTER_PROJECT})
option(LPVIMO_BUILD_EXAMPLES "Build the example runners" ${LPVIMO_MASTER_PROJECT})
option(LPVIMO_BUILD_BENCH "Build lpvimo_bench (Google Benchmark)" ${LPVIMO_MASTER_PROJECT})
option(LPVIMO_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(LPVIMO_WERROR "Treat compiler warnings in lpvimo's own targets as errors" OFF)

if(LPVIMO_MASTER_PROJECT AND NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(LpvimoHelpers)

# Public dependencies: the public headers use Eigen and ceres::Manifold.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Ceres 2.1 REQUIRED)
# Private dependencies: used only inside src/, tests and examples.
find_package(yaml-cpp REQUIRED)
find_package(spdlog REQUIRED)
# PCL: headers only, for the optional adapter include/lpvimo/adapters/pcl_lidar.hpp and its test
# (the library itself does not link PCL; see docs/lidar.md).
find_package(PCL 1.10 REQUIRED COMPONENTS common)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs features2d video calib3d)

add_library(lpvimo)
add_library(lpvimo::lpvimo ALIAS lpvimo)
set_target_properties(lpvimo PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
configure_file(cmake/version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/include/lpvimo/version.hpp @ONLY)
target_include_directories(lpvimo PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(lpvimo PUBLIC cxx_std_17)
target_link_libraries(lpvimo PUBLIC Eigen3::Eigen Ceres::ceres
                             PRIVATE yaml-cpp spdlog::spdlog)
lpvimo_target_warnings(lpvimo)
lpvimo_target_sanitize(lpvimo)

# Each area adds its own sources (one file per area keeps parallel work out of each other's way).
add_subdirectory(src)

if(LPVIMO_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(LPVIMO_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
if(LPVIMO_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

if(LPVIMO_MASTER_PROJECT)
  include(LpvimoInstall)
endif()
