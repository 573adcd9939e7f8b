semap_add_test(test_slam
  preprocess_test.cpp
  synthetic_scene.cpp
  tracking_test.cpp)
