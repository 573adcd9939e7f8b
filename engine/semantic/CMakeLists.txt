target_sources(semap PRIVATE
  segment_fusion.cpp)
