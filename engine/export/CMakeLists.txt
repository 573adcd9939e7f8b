semap_layer(export DEPENDS semantic SOURCES
  colours.cpp
  image.cpp
  output_file.cpp
  overview_pose.cpp
  picture.cpp
  ply.cpp
  semantic_ply.cpp
  stats_json.cpp
  trajectory.cpp
  trajectory_plot.cpp)
# nlohmann/json is header-only and used only inside the library: not part of the installed interface.
find_package(nlohmann_json 3 REQUIRED)
target_link_libraries(semap_export PRIVATE $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)
target_link_libraries(semap_export PUBLIC ${OpenCV_LIBS})
