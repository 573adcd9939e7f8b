# Small types every layer shares (image sizes, the class set and its palette), header only, plus
# the shaders' common/*.glsl headers, which the host code includes as C++.
semap_layer(base)
target_include_directories(semap_base INTERFACE $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/shaders>)
target_link_libraries(semap_base INTERFACE Eigen3::Eigen)
