target_sources(semap PRIVATE
  components.cpp
  geometric_edges.cpp
  semantic_edges.cpp)
