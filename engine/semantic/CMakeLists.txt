target_sources(semap PRIVATE
  segment_fusion.cpp
  semantic_metrics.cpp
  semantic_render.cpp
  surfel_fusion.cpp)
