lpvimo_add_test(lpvimo_polarization_test
  SOURCES mosaic_pattern_test.cpp converter_test.cpp real_mosaic_test.cpp
  LIBS ${OpenCV_LIBS})
