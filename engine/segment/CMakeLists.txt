semap_layer(segment DEPENDS slam SOURCES
  components.cpp
  geometric_edges.cpp
  label_propagation.cpp
  label_table.cpp
  label_write.cpp
  segmenter.cpp
  semantic_edges.cpp)
