lpvimo_add_test(lpvimo_sim_test SOURCES scene_path_test.cpp sensors_test.cpp scene_simulator_test.cpp
                surface_panel_test.cpp)
