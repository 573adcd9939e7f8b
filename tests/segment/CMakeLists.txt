semap_add_test(test_segment
  components_test.cpp
  edges_test.cpp
  label_write_test.cpp
  labels_test.cpp)
