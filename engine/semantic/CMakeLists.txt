semap_layer(semantic DEPENDS segment SOURCES
  block_fusion.cpp
  class_view.cpp
  fusion.cpp
  frame_only_fusion.cpp
  map_labels.cpp
  map_view.cpp
  per_surfel_fusion.cpp
  segment_wise_fusion.cpp
  semantic_metrics.cpp
  semantic_render.cpp
  surfel_fusion.cpp)
