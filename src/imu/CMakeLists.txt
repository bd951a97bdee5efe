target_sources(lpvimo PRIVATE imu_sample.cpp imu_noise.cpp)
