target_sources(semap PRIVATE
  semantic_mapping.cpp)
