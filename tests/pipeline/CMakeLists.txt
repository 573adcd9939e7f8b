semap_add_test(test_pipeline
  semantic_stage_test.cpp)
semap_add_test(test_pipeline_run
  map_views_test.cpp
  pipeline_test.cpp
  scheduler_test.cpp)
semap_add_test(test_pipeline_runner
  runner_test.cpp)
