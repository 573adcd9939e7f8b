# Accuracy and memory runs of the whole pipeline (plain programs: they measure maps, not loops).
add_executable(semantic_modes semantic_modes.cpp)
target_link_libraries(semantic_modes PRIVATE semap semap_tool_options)
set_target_properties(semantic_modes PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/benchmarks)
semap_target_options(semantic_modes)
