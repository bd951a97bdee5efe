target_sources(lpvimo PRIVATE config_reader.cpp)
