target_sources(semap PRIVATE
  depth_metric.cpp
  depth_pyramid.cpp
  normal_map.cpp
  vertex_map.cpp)
