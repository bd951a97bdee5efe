lpvimo_add_test(lpvimo_core_test SOURCES so3_test.cpp se3_test.cpp pose_manifold_test.cpp
                nav_state_test.cpp)
