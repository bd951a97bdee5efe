lpvimo_add_test(lpvimo_backend_test SOURCES marginalization_test.cpp pose_prior_factor_test.cpp
                pose_graph_test.cpp
                sliding_window_test.cpp sliding_window_landmark_test.cpp lidar_measurement_test.cpp
                state_propagation_covariance_test.cpp)
lpvimo_add_test(lpvimo_estimator_test SOURCES estimator_test.cpp estimator_input_test.cpp
                outage_placement_test.cpp outage_track_test.cpp)
target_include_directories(lpvimo_estimator_test PRIVATE ${PROJECT_SOURCE_DIR}/src/backend)
lpvimo_add_test(lpvimo_estimator_visual_test SOURCES estimator_visual_test.cpp)
# 20 s of scene a with the IMU alone, twice (a few seconds in Release).
lpvimo_add_test(lpvimo_estimator_non_holonomic_test SOURCES estimator_non_holonomic_test.cpp)
# 14 s of camera simulation run twice (about 20 s in Release): the release run only.
lpvimo_add_test(lpvimo_estimator_vio_test SOURCES estimator_vio_test.cpp LABELS slow)
# 100 s of scene c in LIO mode (about a minute in Release): covered by the release run only.
lpvimo_add_test(lpvimo_estimator_degenerate_test SOURCES estimator_degenerate_test.cpp LABELS slow)
# IMU outages of 1–4 s on scene a, up to 25 s of simulation (about 20 s in Release).
lpvimo_add_test(lpvimo_estimator_outage_test SOURCES estimator_outage_test.cpp LABELS slow)
