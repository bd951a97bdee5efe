target_sources(lpvimo PRIVATE factor.cpp marginalization.cpp)
