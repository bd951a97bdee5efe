target_sources(lpvimo PRIVATE imu_simulator.cpp)
target_sources(lpvimo PRIVATE smooth_random_trajectory.cpp)
