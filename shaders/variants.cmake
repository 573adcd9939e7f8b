# Kernel variants: the same source built with other definitions (semap_add_kernel DEFINES).

# slam/surfel_resolve reading slam/surfel_splat64's packed (depth, id) words.
semap_add_kernel(NAME slam/surfel_resolve_packed SOURCE ${CMAKE_CURRENT_SOURCE_DIR}/slam/surfel_resolve.comp DEFINES PACKED=1)


# slam/surfel_splat64 that also marks the fusion's index-map occupancy (one pass instead of
# slam/index_occupancy over the finished map).
semap_add_kernel(NAME slam/surfel_splat64_occupancy SOURCE ${CMAKE_CURRENT_SOURCE_DIR}/slam/surfel_splat64.comp DEFINES OCCUPANCY=1)

# gpu/copy reading its source through a uniform texel buffer (engine/gpu's texel bindings).
semap_add_kernel(NAME gpu/copy_texels SOURCE ${CMAKE_CURRENT_SOURCE_DIR}/gpu/copy.comp DEFINES TEXELS=1)

# The Low-Res Net's kernels reading their activation input (and the Winograd output transform its
# products and residual) through uniform texel buffers (shaders/cnn/act_in.glsl); the plain
# kernels are the storage-buffer path for ranges over the device's maxTexelBufferElements.
foreach(k conv2d_uniform conv_transpose_uniform winograd_input winograd_output max_pool preprocess)
  semap_add_kernel(NAME cnn/${k}_texels SOURCE ${CMAKE_CURRENT_SOURCE_DIR}/cnn/${k}.comp DEFINES TEXELS=1)
endforeach()
