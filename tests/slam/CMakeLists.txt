semap_add_test(test_slam
  preprocess_test.cpp)
