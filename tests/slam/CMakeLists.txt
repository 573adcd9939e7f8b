semap_add_test(test_slam
  export_test.cpp
  filters_test.cpp
  preprocess_test.cpp
  surfel_fuse_test.cpp
  surfel_test.cpp
  synthetic_scene.cpp
  tracking_test.cpp)
