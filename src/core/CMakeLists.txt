target_sources(lpvimo PRIVATE error.cpp so3.cpp se3.cpp pose_manifold.cpp nav_state.cpp)
