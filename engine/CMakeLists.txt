# libsemap: one static library per layer, each seeing only its own headers and those of the
# layers it depends on, so an #include that reaches up a layer fails to compile:
#
#   base ← gpu ← io, slam, cnn ← segment ← semantic ← export ← pipeline
#
# (base: small shared types; export: run statistics and file writers, below the pipeline that
# fills them.) Each layer's include root holds one entry, a link to its own folder
# (build/layers/<layer>/<layer> -> engine/<layer>), and reaches the layers below through
# target_link_libraries(PUBLIC). `semap` is all of them, for programs.

# semap_layer(NAME [SOURCES file...] [DEPENDS layer...]): the library semap_<NAME> of engine/<NAME>.
function(semap_layer name)
  cmake_parse_arguments(L "" "" "SOURCES;DEPENDS" ${ARGN})
  set(root ${PROJECT_BINARY_DIR}/layers/${name})
  file(MAKE_DIRECTORY ${root})
  file(CREATE_LINK ${CMAKE_CURRENT_SOURCE_DIR} ${root}/${name} SYMBOLIC)
  set(deps)
  foreach(d IN LISTS L_DEPENDS)
    list(APPEND deps semap_${d})
  endforeach()
  if(L_SOURCES)
    add_library(semap_${name} STATIC ${L_SOURCES})
    target_include_directories(semap_${name} PUBLIC $<BUILD_INTERFACE:${root}>)
    target_link_libraries(semap_${name} PUBLIC ${deps})
    semap_target_options(semap_${name})
  else()
    add_library(semap_${name} INTERFACE)
    target_include_directories(semap_${name} INTERFACE $<BUILD_INTERFACE:${root}>)
    target_link_libraries(semap_${name} INTERFACE ${deps})
  endif()
  set_property(GLOBAL APPEND PROPERTY SEMAP_LAYERS semap_${name})
endfunction()

foreach(layer base gpu io slam cnn segment semantic export pipeline)
  add_subdirectory(${layer})
endforeach()

add_library(semap INTERFACE)
add_library(semap::semap ALIAS semap)
get_property(semap_layers GLOBAL PROPERTY SEMAP_LAYERS)
target_link_libraries(semap INTERFACE ${semap_layers})
