target_sources(lpvimo PRIVATE pose_trajectory.cpp associate.cpp align.cpp metrics.cpp rpe.cpp
                              report.cpp plot.cpp plot_canvas.cpp)
target_link_libraries(lpvimo PRIVATE ${OpenCV_LIBS})
