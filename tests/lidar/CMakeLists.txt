lpvimo_add_test(lpvimo_lidar_test SOURCES
  cloud_io_test.cpp
  degeneracy_test.cpp
  deskew_test.cpp
  feature_extractor_test.cpp
  local_map_test.cpp
  real_scan_test.cpp
  registration_prior_test.cpp
  residuals_test.cpp
  scan_preprocess_test.cpp
  scan_registration_test.cpp)

# The optional PCL adapter header (PCL headers only; its own executable keeps PCL's slow headers
# out of the main LiDAR test).
lpvimo_add_test(lpvimo_lidar_pcl_adapter_test SOURCES pcl_adapter_test.cpp)
target_include_directories(lpvimo_lidar_pcl_adapter_test SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
