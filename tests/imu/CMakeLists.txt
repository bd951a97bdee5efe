lpvimo_add_test(lpvimo_imu_test SOURCES imu_simulator_test.cpp preintegration_test.cpp
                imu_factor_test.cpp LIBS Ceres::ceres)
lpvimo_add_test(lpvimo_imu_realdata_test SOURCES asl_csv.cpp euroc_preintegration_test.cpp
                crazyflie_gyro_test.cpp)
