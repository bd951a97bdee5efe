target_sources(lpvimo PRIVATE config_reader.cpp)
target_sources(lpvimo PRIVATE trajectory_text.cpp)
target_sources(lpvimo PRIVATE trajectory_read.cpp)
target_sources(lpvimo PRIVATE trajectory_write.cpp)
