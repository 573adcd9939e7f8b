target_sources(semap PRIVATE
  evaluation.cpp
  frame_log.cpp
  map_views.cpp
  pipeline.cpp
  results.cpp
  runner.cpp
  semantic_mapping.cpp)
