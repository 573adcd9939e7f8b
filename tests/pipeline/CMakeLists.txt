semap_add_test(test_pipeline
  semantic_mapping_test.cpp)
