# Kernel variants: the same source built with other definitions (semap_add_kernel DEFINES).

# slam/surfel_resolve reading slam/surfel_splat64's packed (depth, id) words.
semap_add_kernel(NAME slam/surfel_resolve_packed SOURCE ${CMAKE_CURRENT_SOURCE_DIR}/slam/surfel_resolve.comp DEFINES PACKED=1)



# gpu/copy reading its source through a uniform texel buffer (engine/gpu's texel bindings).
semap_add_kernel(NAME gpu/copy_texels SOURCE ${CMAKE_CURRENT_SOURCE_DIR}/gpu/copy.comp DEFINES TEXELS=1)

# slam/surfel_fuse reading the frame, the association and the surfels through uniform texel
# buffers (the storage form stays for devices with small texel views).
semap_add_kernel(NAME slam/surfel_fuse_texels SOURCE ${CMAKE_CURRENT_SOURCE_DIR}/slam/surfel_fuse.comp DEFINES TEXELS=1)

# segment/geometric_edges reading the vertex and normal maps through uniform texel buffers.
semap_add_kernel(NAME segment/geometric_edges_texels SOURCE ${CMAKE_CURRENT_SOURCE_DIR}/segment/geometric_edges.comp DEFINES TEXELS=1)
# segment/semantic_edges reading the geometric edges and the filtered classes through them too.
semap_add_kernel(NAME segment/semantic_edges_texels SOURCE ${CMAKE_CURRENT_SOURCE_DIR}/segment/semantic_edges.comp DEFINES TEXELS=1)

# The one-pass splats and their resolve reading the surfels (and the packed words) through
# uniform texel buffers (slam::SurfelMap picks them where the device's views span the map).
semap_add_kernel(NAME slam/surfel_splat64_texels SOURCE ${CMAKE_CURRENT_SOURCE_DIR}/slam/surfel_splat64.comp DEFINES TEXELS=1)
semap_add_kernel(NAME slam/surfel_resolve_packed_texels SOURCE ${CMAKE_CURRENT_SOURCE_DIR}/slam/surfel_resolve.comp DEFINES PACKED=1 TEXELS=1)

# The map's compaction and the labels' write and rendering, reading the surfels (and the frame's
# maps) through uniform texel buffers.
semap_add_kernel(NAME slam/surfel_cleanup_texels SOURCE ${CMAKE_CURRENT_SOURCE_DIR}/slam/surfel_cleanup.comp DEFINES TEXELS=1)
semap_add_kernel(NAME segment/label_write_texels SOURCE ${CMAKE_CURRENT_SOURCE_DIR}/segment/label_write.comp DEFINES TEXELS=1)
semap_add_kernel(NAME semantic/label_map_texels SOURCE ${CMAKE_CURRENT_SOURCE_DIR}/semantic/label_map.comp DEFINES TEXELS=1)

# slam/icp_reduce reading the frame and model maps through uniform texel buffers (chosen by
# engine/slam/icp_reduce.cpp while the maps fit the device's maxTexelBufferElements).
semap_add_kernel(NAME slam/icp_reduce_texels SOURCE ${CMAKE_CURRENT_SOURCE_DIR}/slam/icp_reduce.comp DEFINES TEXELS=1)
# Both with the rolling-shutter correction (ROLLING_SHUTTER=1: engine/slam/icp_reduce.cpp for a
# sensor with a readout time); the global-shutter builds above are compiled without its code.
semap_add_kernel(NAME slam/icp_reduce_rs SOURCE ${CMAKE_CURRENT_SOURCE_DIR}/slam/icp_reduce.comp DEFINES ROLLING_SHUTTER=1)
semap_add_kernel(NAME slam/icp_reduce_rs_texels SOURCE ${CMAKE_CURRENT_SOURCE_DIR}/slam/icp_reduce.comp DEFINES ROLLING_SHUTTER=1 TEXELS=1)

# The preprocessing kernels reading their input map through a uniform texel buffer (the same
# choice, engine/slam/texel_reads.hpp).
foreach(k IN ITEMS depth_metric bilateral vertex_map vertex_pyramid normal_map intensity intensity_gradient)
  semap_add_kernel(NAME slam/${k}_texels SOURCE ${CMAKE_CURRENT_SOURCE_DIR}/slam/${k}.comp DEFINES TEXELS=1)
endforeach()

# The Low-Res Net's kernels reading their activation input (and the Winograd output transform its
# products and residual) through uniform texel buffers (shaders/cnn/act_in.glsl); the plain
# kernels are the storage-buffer path for ranges over the device's maxTexelBufferElements.
# conv2d_uniform, conv_transpose_uniform and winograd_gemm_uniform read their weights (and the
# products their tiles) through texel buffers too.
foreach(k conv2d_uniform conv_transpose_uniform winograd_input winograd_gemm_uniform winograd_output max_pool preprocess eltwise)
  semap_add_kernel(NAME cnn/${k}_texels SOURCE ${CMAKE_CURRENT_SOURCE_DIR}/cnn/${k}.comp DEFINES TEXELS=1)
endforeach()

# slam/surfel_associate in one pass with 64-bit atomics, and both through uniform texel buffers.
semap_add_kernel(NAME slam/surfel_associate64 SOURCE ${CMAKE_CURRENT_SOURCE_DIR}/slam/surfel_associate.comp DEFINES PACKED64=1)
semap_add_kernel(NAME slam/surfel_associate64_texels SOURCE ${CMAKE_CURRENT_SOURCE_DIR}/slam/surfel_associate.comp DEFINES PACKED64=1 TEXELS=1)
semap_add_kernel(NAME slam/surfel_associate_texels SOURCE ${CMAKE_CURRENT_SOURCE_DIR}/slam/surfel_associate.comp DEFINES TEXELS=1)
