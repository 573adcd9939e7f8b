# The results' formats (colours, overview pose, labelled PLY, stats.json): plain CPU tests.
semap_add_test(test_export
  colours_test.cpp
  output_file_test.cpp
  overview_pose_test.cpp
  picture_test.cpp
  semantic_ply_test.cpp
  stats_json_test.cpp)
find_package(nlohmann_json 3 REQUIRED)
target_link_libraries(test_export PRIVATE nlohmann_json::nlohmann_json)
