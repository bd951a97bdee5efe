# LiDAR front end: Eigen only. PCL is not used here: its io module drags VTK (whose MPI target
# breaks configuration) into the link, and its FLANN kd-tree pays an OpenMP region per query
# (see point_kdtree.cpp and docs/lidar.md).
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
