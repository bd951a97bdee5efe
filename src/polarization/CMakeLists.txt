target_sources(lpvimo PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/mosaic_pattern.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/polarization_converter.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/convert_u8_sse2.cpp)
