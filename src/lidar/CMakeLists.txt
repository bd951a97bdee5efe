# LiDAR front end. PCL (kd-tree only) is private and included by point_kdtree.cpp alone; pcl_io is not
# linked because it drags VTK (whose MPI target breaks configuration) into the link.
target_sources(lpvimo PRIVATE
  cloud_alignment.cpp
  cloud_io.cpp
  degeneracy.cpp
  deskew.cpp
  feature_extractor.cpp
  local_map.cpp
  point_kdtree.cpp
  registration_residuals.cpp
  scan_preprocess.cpp
  scan_registration.cpp
  voxel_filter.cpp)
target_include_directories(lpvimo SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_link_libraries(lpvimo PRIVATE pcl_common pcl_kdtree)
