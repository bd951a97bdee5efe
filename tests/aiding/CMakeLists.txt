lpvimo_add_test(lpvimo_aiding_test SOURCES magnetometer_test.cpp ellipsoid_fit_test.cpp
                magnetometer_scene_test.cpp heading_factor_test.cpp
                flow_factor_test.cpp range_height_test.cpp
                aiding_config_test.cpp crazyflie_flow_test.cpp LIBS Ceres::ceres)
