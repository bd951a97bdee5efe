# lpvimo_bench: one Google Benchmark binary; each area adds its bench_<area>.cpp here.
file(GLOB LPVIMO_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
if(LPVIMO_BENCH_SOURCES)
  add_executable(lpvimo_bench ${LPVIMO_BENCH_SOURCES})
  target_link_libraries(lpvimo_bench PRIVATE lpvimo::lpvimo benchmark::benchmark_main)
  lpvimo_target_warnings(lpvimo_bench)
  target_link_libraries(lpvimo_bench PRIVATE ${OpenCV_LIBS})
endif()
