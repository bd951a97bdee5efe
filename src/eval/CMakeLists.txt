target_sources(lpvimo PRIVATE pose_trajectory.cpp associate.cpp align.cpp metrics.cpp rpe.cpp)
