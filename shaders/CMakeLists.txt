# Every shaders/<stage>/<name>.comp becomes the kernel "<stage>/<name>".
# Variants (the same source with other -D definitions) are added below with semap_add_kernel.
file(GLOB_RECURSE semap_comp_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.comp)
foreach(src IN LISTS semap_comp_files)
  file(RELATIVE_PATH rel ${CMAKE_CURRENT_SOURCE_DIR} ${src})
  string(REGEX REPLACE "\\.comp$" "" name "${rel}")
  semap_add_kernel(NAME ${name} SOURCE ${src})
endforeach()

include(${CMAKE_CURRENT_SOURCE_DIR}/variants.cmake OPTIONAL)
semap_finish_kernels(semap_shaders)
