target_sources(semap PRIVATE
  evaluation.cpp
  map_views.cpp
  pipeline.cpp
  results.cpp
  runner.cpp
  semantic_mapping.cpp)
