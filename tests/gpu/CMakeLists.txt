semap_add_test(test_gpu
  command_stream_test.cpp
  context_test.cpp
  buffer_test.cpp
  kernel_test.cpp
  reduce_test.cpp)
