target_sources(lpvimo PRIVATE factor.cpp marginalization.cpp pose_prior_factor.cpp sliding_window.cpp
                              relative_pose_factor.cpp pose_graph.cpp)
target_sources(lpvimo PRIVATE estimator_config.cpp health.cpp lidar_measurement.cpp)
target_sources(lpvimo PRIVATE state_propagation_covariance.cpp imu_scan_motion.cpp lidar_frontend.cpp outage_placement.cpp outage_track.cpp
                              aiding_fusion.cpp visual_config.cpp visual_fusion.cpp
                              estimator.cpp)
