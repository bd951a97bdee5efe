lpvimo_add_test(lpvimo_imu_test SOURCES imu_simulator_test.cpp preintegration_test.cpp
                imu_factor_test.cpp LIBS Ceres::ceres)
