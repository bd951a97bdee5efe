lpvimo_add_test(lpvimo_eval_test
  SOURCES trajectory_io_test.cpp associate_test.cpp align_test.cpp metrics_test.cpp
          plot_report_test.cpp evo_agreement_test.cpp
  LIBS ${OpenCV_LIBS})
