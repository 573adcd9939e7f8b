target_sources(semap PRIVATE
  pipeline.cpp
  semantic_mapping.cpp)
