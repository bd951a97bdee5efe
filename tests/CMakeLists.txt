find_package(GTest REQUIRED)
include(GoogleTest)

# Helpers shared by every test executable: numeric differentiation, data paths.
add_library(lpvimo_test_support STATIC support/numeric_diff.cpp support/test_data.cpp
                                       support/cost_check.cpp)
target_include_directories(lpvimo_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(lpvimo_test_support PUBLIC lpvimo::lpvimo GTest::gtest)
lpvimo_target_warnings(lpvimo_test_support)
lpvimo_target_sanitize(lpvimo_test_support)

set(LPVIMO_TEST_AREAS core io imu lidar polarization vision aiding backend sim eval)
foreach(area IN LISTS LPVIMO_TEST_AREAS)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()

# The example runners chained as a user runs them (simulate, run, evaluate), with their outputs
# checked (the sanitizer build has no examples, so the Release run only).
if(TARGET lpvimo_sim AND TARGET lpvimo_run AND TARGET lpvimo_eval)
  add_test(NAME runners_end_to_end
    COMMAND ${CMAKE_COMMAND}
      -DSIM=$<TARGET_FILE:lpvimo_sim> -DRUN=$<TARGET_FILE:lpvimo_run>
      -DEVAL=$<TARGET_FILE:lpvimo_eval> -DCONFIG=${PROJECT_SOURCE_DIR}/configs/liomo.yaml
      -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/runners_work
      -P ${CMAKE_CURRENT_SOURCE_DIR}/runners/end_to_end.cmake)
  set_tests_properties(runners_end_to_end PROPERTIES LABELS "integration" TIMEOUT 600)
endif()

# Installs lpvimo into a temporary prefix and builds + runs tests/downstream against it with
# find_package(lpvimo CONFIG REQUIRED): the minimal example users copy.
if(NOT LPVIMO_SANITIZE)
  add_test(NAME downstream_find_package
    COMMAND ${CMAKE_COMMAND}
      -DBINARY_DIR=${PROJECT_BINARY_DIR}
      -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/downstream
      -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/downstream_work
      -DGENERATOR=${CMAKE_GENERATOR}
      -P ${CMAKE_CURRENT_SOURCE_DIR}/downstream/run_downstream.cmake)
  set_tests_properties(downstream_find_package PROPERTIES LABELS "integration" TIMEOUT 600)
endif()
