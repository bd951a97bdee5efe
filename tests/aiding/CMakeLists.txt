lpvimo_add_test(lpvimo_aiding_test SOURCES magnetometer_test.cpp ellipsoid_fit_test.cpp
                magnetometer_scene_test.cpp heading_factor_test.cpp
                flow_factor_test.cpp range_height_test.cpp
                aiding_config_test.cpp crazyflie_flow_test.cpp acc_fault_monitor_test.cpp
                flow_dropped_frames_test.cpp frame_period_check_test.cpp range_at_stamp_test.cpp
                non_holonomic_factor_test.cpp
                LIBS Ceres::ceres)

# The Crazyflie flight runner, dead-reckoning baseline and ATE (shared by the fusion test and
# the development probe).
add_library(lpvimo_crazyflie_run STATIC crazyflie_run.cpp)
target_link_libraries(lpvimo_crazyflie_run PUBLIC lpvimo::lpvimo)
lpvimo_target_warnings(lpvimo_crazyflie_run)
lpvimo_target_sanitize(lpvimo_crazyflie_run)

# Runs the estimator over two real flights (about a minute each): `slow`, covered by the release
# run only (the sanitizer run would take several times as long).
lpvimo_add_test(lpvimo_crazyflie_fusion_test SOURCES crazyflie_fusion_test.cpp
                LIBS lpvimo_crazyflie_run LABELS slow)

# Development probe: crazyflie_probe FLIGHT CONFIG [STATES.csv] (ATE, baselines, per-state CSV).
add_executable(crazyflie_probe crazyflie_probe.cpp)
target_link_libraries(crazyflie_probe PRIVATE lpvimo_crazyflie_run)
lpvimo_target_warnings(crazyflie_probe)
