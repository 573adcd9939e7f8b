semap_layer(slam DEPENDS gpu SOURCES
  bilateral.cpp
  dense_slam.cpp
  depth_metric.cpp
  icp_reduce.cpp
  intensity.cpp
  intensity_gradient.cpp
  normal_map.cpp
  preprocess.cpp
  surfel_map.cpp
  tracker.cpp
  vertex_map.cpp
  vertex_pyramid.cpp)
