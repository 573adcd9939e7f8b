semap_add_benchmark(bench_gpu gpu_bench.cpp)

# A probe of the device (raw Vulkan, not the engine): gathers through storage buffers against
# uniform texel buffers. Its shader is compiled next to it, not embedded.
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/texel_gather_probe.spv
  COMMAND Vulkan::glslc --target-env=vulkan1.2 -O -Werror -o ${CMAKE_CURRENT_BINARY_DIR}/texel_gather_probe.spv
          ${CMAKE_CURRENT_SOURCE_DIR}/texel_gather_probe.comp
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/texel_gather_probe.comp
  COMMENT "glslc texel_gather_probe"
  VERBATIM)
add_executable(texel_gather_probe texel_gather_probe.cpp ${CMAKE_CURRENT_BINARY_DIR}/texel_gather_probe.spv)
target_link_libraries(texel_gather_probe PRIVATE Vulkan::Vulkan)
target_compile_definitions(texel_gather_probe PRIVATE SEMAP_TEXEL_PROBE_SPV="${CMAKE_CURRENT_BINARY_DIR}/texel_gather_probe.spv")
target_compile_features(texel_gather_probe PRIVATE cxx_std_20)
