semap_layer(pipeline DEPENDS export cnn io semantic SOURCES
  evaluation.cpp
  frame_log.cpp
  map_views.cpp
  pipeline.cpp
  results.cpp
  runner.cpp
  semantic_stage.cpp)
