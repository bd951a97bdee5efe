lpvimo_add_test(lpvimo_imu_test SOURCES imu_simulator_test.cpp preintegration_test.cpp
                imu_factor_test.cpp imu_propagation_test.cpp static_init_test.cpp asl_csv.cpp
                LIBS Ceres::ceres)
# Whole-flight real-data checks: a few seconds in Release, much longer under the sanitizers.
lpvimo_add_test(lpvimo_imu_realdata_test SOURCES asl_csv.cpp euroc_preintegration_test.cpp
                crazyflie_gyro_test.cpp LABELS slow)
