target_sources(lpvimo PRIVATE magnetometer_model.cpp ellipsoid_fit.cpp magnetometer_gate.cpp
                              heading_factor.cpp non_holonomic_factor.cpp robust_loss.cpp flow_model.cpp flow_factor.cpp
                              flow_gate.cpp range_height.cpp ground_level_tracker.cpp
                              aiding_config.cpp acc_fault_monitor.cpp flow_dropped_frames.cpp
                              frame_period_check.cpp range_at_stamp.cpp)
