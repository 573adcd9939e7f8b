semap_add_test(test_semantic
  segment_fusion_test.cpp)
