lpvimo_add_test(lpvimo_eval_test
  SOURCES trajectory_io_test.cpp associate_test.cpp align_test.cpp metrics_test.cpp
          plot_report_test.cpp evo_agreement_test.cpp
  LIBS ${OpenCV_LIBS})

# The issue's commands print evo's four numbers (10 significant digits by default).
set(LPVIMO_EVO_DIR ${PROJECT_SOURCE_DIR}/../shared/data/evo)
if(TARGET lpvimo_eval AND EXISTS ${LPVIMO_EVO_DIR}/KITTI_00_gt.txt)
  foreach(case "ORB;1\\.303449715;0\\.2262613433" "SPTAM;3\\.738487908;0\\.2760710904")
    list(GET case 0 est)
    list(GET case 1 ape)
    list(GET case 2 rpe)
    add_test(NAME lpvimo_eval_cli_ape_${est}
      COMMAND lpvimo_eval --ref ${LPVIMO_EVO_DIR}/KITTI_00_gt.txt
              --est ${LPVIMO_EVO_DIR}/KITTI_00_${est}.txt --align se3 --no-plots
              --out ${CMAKE_CURRENT_BINARY_DIR}/cli_ape_${est})
    set_tests_properties(lpvimo_eval_cli_ape_${est} PROPERTIES
      PASS_REGULAR_EXPRESSION "APE translation \\[m\\] +${ape}" LABELS unit)
    add_test(NAME lpvimo_eval_cli_rpe_${est}
      COMMAND lpvimo_eval --ref ${LPVIMO_EVO_DIR}/KITTI_00_gt.txt
              --est ${LPVIMO_EVO_DIR}/KITTI_00_${est}.txt --align none --rpe-delta 10
              --rpe-unit m --rpe-pairs estimate --no-plots
              --out ${CMAKE_CURRENT_BINARY_DIR}/cli_rpe_${est})
    set_tests_properties(lpvimo_eval_cli_rpe_${est} PROPERTIES
      PASS_REGULAR_EXPRESSION "RPE translation \\[m\\] +${rpe}" LABELS unit)
  endforeach()
  # A bad --plot-plane or --precision is refused before anything is computed or written (the
  # plot plane was first looked at when drawing, after stats.json). Plots on: they read the plane.
  foreach(case "plot_plane;--plot-plane;zz;unknown plot plane 'zz'"
               "precision;--precision;-3;--precision must be >= 0")
    list(GET case 0 name)
    list(GET case 1 option)
    list(GET case 2 value)
    list(GET case 3 message)
    add_test(NAME lpvimo_eval_cli_bad_${name}
      COMMAND lpvimo_eval --ref ${LPVIMO_EVO_DIR}/KITTI_00_gt.txt
              --est ${LPVIMO_EVO_DIR}/KITTI_00_ORB.txt ${option} ${value}
              --out ${CMAKE_CURRENT_BINARY_DIR}/cli_bad_${name})
    set_tests_properties(lpvimo_eval_cli_bad_${name} PROPERTIES
      PASS_REGULAR_EXPRESSION "lpvimo_eval: error: ${message}" FAIL_REGULAR_EXPRESSION "wrote"
      LABELS unit)
  endforeach()
endif()
