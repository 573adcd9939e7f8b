# libsemap: one folder per stage, each adding its sources to this one library.
add_library(semap STATIC)
add_library(semap::semap ALIAS semap)
target_include_directories(semap PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/shaders>)  # shared GLSL/C++ headers (common/*.glsl)
target_link_libraries(semap PUBLIC Vulkan::Vulkan Eigen3::Eigen ${OpenCV_LIBS} Threads::Threads
                            PRIVATE semap_shaders)
semap_target_options(semap)

foreach(stage gpu io slam segment cnn semantic pipeline export)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${stage}/CMakeLists.txt)
    add_subdirectory(${stage})
  endif()
endforeach()
