# Google Benchmark programs, one folder per engine stage (benchmarks/<stage>/CMakeLists.txt).
# They are built with the project but never run by ctest: speed is measured, not asserted.
find_package(benchmark REQUIRED)

function(semap_add_benchmark name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE semap semap_tool_options benchmark::benchmark)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/benchmarks)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/benchmarks)
  semap_target_options(${name})
endfunction()

foreach(stage gpu io slam segment cnn semantic pipeline export)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${stage}/CMakeLists.txt)
    add_subdirectory(${stage})
  endif()
endforeach()
