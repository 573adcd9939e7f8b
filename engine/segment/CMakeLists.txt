target_sources(semap PRIVATE
  components.cpp
  geometric_edges.cpp
  label_propagation.cpp
  label_table.cpp
  label_write.cpp
  semantic_edges.cpp)
