add_executable(semap_cli
  semap/args.cpp
  semap/main.cpp
  semap/devices.cpp)
set_target_properties(semap_cli PROPERTIES OUTPUT_NAME semap RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_include_directories(semap_cli PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(semap_cli PRIVATE semap)
semap_target_options(semap_cli)
