lpvimo_add_test(lpvimo_sim_test SOURCES scene_path_test.cpp sensors_test.cpp scene_simulator_test.cpp
                surface_panel_test.cpp)
if(TARGET lpvimo_sim_report)  # built with the examples
  lpvimo_add_test(lpvimo_sim_report_test SOURCES scene_statistics_test.cpp LIBS lpvimo_sim_report)
endif()
