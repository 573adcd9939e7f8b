target_sources(semap PRIVATE
  image.cpp
  ply.cpp
  trajectory.cpp)
