target_sources(lpvimo PRIVATE factor.cpp marginalization.cpp pose_prior_factor.cpp sliding_window.cpp)
