# Kernel variants: the same source built with other definitions (semap_add_kernel DEFINES).

# slam/surfel_resolve reading slam/surfel_splat64's packed (depth, id) words.
semap_add_kernel(NAME slam/surfel_resolve_packed SOURCE ${CMAKE_CURRENT_SOURCE_DIR}/slam/surfel_resolve.comp DEFINES PACKED=1)

