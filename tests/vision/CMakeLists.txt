lpvimo_add_test(lpvimo_vision_test
  SOURCES camera_test.cpp feature_tracker_test.cpp euroc_tracking_test.cpp
          polarized_low_texture_test.cpp epipolar_inliers_test.cpp
          shi_tomasi_test.cpp image_border_test.cpp positive_on_unit_interval_test.cpp
          true_body_pose_test.cpp rotation_from_tracks_test.cpp epipolar_distance_test.cpp
          feature_channels_test.cpp reprojection_factor_test.cpp triangulation_test.cpp
          simulated_triangulation_test.cpp velocity_from_tracks_test.cpp
  LIBS ${OpenCV_LIBS})
target_include_directories(lpvimo_vision_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../polarization)
target_include_directories(lpvimo_vision_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../../src/vision)
# The ground-truth pose and the rotation fit of the lpvimo_track example (headers only).
target_include_directories(lpvimo_vision_test PRIVATE ${PROJECT_SOURCE_DIR}/examples/lpvimo_track)
