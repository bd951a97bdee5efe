target_sources(lpvimo PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/pinhole_radtan_camera.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/feature_tracker_config.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/feature_channels.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/epipolar_inliers.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/image_border.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/epipolar_distance.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/shi_tomasi.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/reprojection_factor.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/triangulation.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/velocity_from_tracks.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/feature_tracker.cpp)
target_include_directories(lpvimo SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(lpvimo PRIVATE ${OpenCV_LIBS})
