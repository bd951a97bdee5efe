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

# The small runners refuse bad input with a message and a non-zero exit (each printed a result
# before: a NaN transform, NaN per-frame figures, a fit from unordered stamps or a negative
# field taken for "unknown").
set(LPVIMO_RUNNER_DATA ${CMAKE_CURRENT_SOURCE_DIR}/runners/data)
set(LPVIMO_LIDAR_DATA ${PROJECT_SOURCE_DIR}/../shared/data/lidar)
set(runner_cases)  # name|command,arg,...|expected message (no ';' inside: a CMake list)
if(TARGET lpvimo_magcal)
  list(APPEND runner_cases
    "magcal_stamps|$<TARGET_FILE:lpvimo_magcal>,--csv,${LPVIMO_RUNNER_DATA}/mag_repeated_stamps.csv|does not increase"
    "magcal_field|$<TARGET_FILE:lpvimo_magcal>,--csv,${LPVIMO_RUNNER_DATA}/mag_two_readings.csv,--field-uT,-50|field_uT must be 0 .unknown. or in")
endif()
if(TARGET lpvimo_track)
  list(APPEND runner_cases
    "track_no_frames|$<TARGET_FILE:lpvimo_track>,--dataset,${LPVIMO_RUNNER_DATA}/no_frames|cam0 lists no frames")
endif()
if(TARGET lpvimo_register AND EXISTS ${LPVIMO_LIDAR_DATA}/source.ply)
  list(APPEND runner_cases
    "register_nan_init|$<TARGET_FILE:lpvimo_register>,${LPVIMO_LIDAR_DATA}/source.ply,${LPVIMO_LIDAR_DATA}/target.ply,--init,0,0,0,0,0,nan|lpvimo_register: --init: every value must be finite")
endif()
if(TARGET lpvimo_outages)
  list(APPEND runner_cases
    "outages_window|$<TARGET_FILE:lpvimo_outages>,--config,${PROJECT_SOURCE_DIR}/configs/lio.yaml,--imu,4|--imu: '4' is not START.LENGTH"
    "outages_seeds|$<TARGET_FILE:lpvimo_outages>,--config,${PROJECT_SOURCE_DIR}/configs/lio.yaml,--seeds,9-3|--seeds: '9-3' is not N or FIRST-LAST")
endif()
set(LPVIMO_MOSAIC ${PROJECT_SOURCE_DIR}/../shared/data/polarization/polarizer_IMX250MZR.png)
if(TARGET lpvimo_polarize AND EXISTS ${LPVIMO_MOSAIC})
  list(APPEND runner_cases
    "polarize_bit_depth_on_8_bit|$<TARGET_FILE:lpvimo_polarize>,${LPVIMO_MOSAIC},--out,${CMAKE_CURRENT_BINARY_DIR}/polarize_bit_depth,--bit-depth,12|an 8-bit mosaic. --bit-depth and --msb-aligned describe a 16-bit one")
endif()
foreach(case IN LISTS runner_cases)
  string(REPLACE "|" ";" parts "${case}")
  list(GET parts 0 name)
  list(GET parts 1 command)
  list(GET parts 2 message)
  string(REPLACE "," ";" command "${command}")
  add_test(NAME runner_bad_input_${name} COMMAND ${command})
  set_tests_properties(runner_bad_input_${name} PROPERTIES PASS_REGULAR_EXPRESSION "${message}"
                       LABELS unit)
endforeach()

# lpvimo_outages through one IMU outage: its summary of one run (the estimator's own outage
# tests are tests/backend/estimator_outage_test.cpp).
if(TARGET lpvimo_outages)
  add_test(NAME runner_outages_one_run
    COMMAND lpvimo_outages --scene a --config ${PROJECT_SOURCE_DIR}/configs/lio.yaml --seeds 101
            --duration 8 --imu 4,1 --lidar 4.5,0.3)
  set_tests_properties(runner_outages_one_run PROPERTIES LABELS "integration" TIMEOUT 300
    PASS_REGULAR_EXPRESSION
      "1 runs. failed [(]exception, no state, non-finite state, message unaccounted[)]: 0\none restart per IMU outage: 1 of 1\n")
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
