# Installing libsemap as a CMake package: `cmake --install build --prefix P` puts the library,
# its layers' static libraries, its public headers and semapConfig.cmake under P, so that another project's
# `find_package(semap)` + `target_link_libraries(app PRIVATE semap::semap)` works (see
# tools/example). The `semap` program is installed too.
#
# The public headers are pipeline/pipeline.hpp and base/classes.hpp and whatever they include
# from the project (engine/ and shaders/common/), found by following their #include "..."
# lines, so the set stays as small as the pipeline's interface and follows it when it changes.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(SEMAP_PUBLIC_HEADERS pipeline/pipeline.hpp base/classes.hpp)
set(SEMAP_INSTALL_INCLUDEDIR ${CMAKE_INSTALL_INCLUDEDIR}/semap)
set(SEMAP_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/semap)

# semap_header_closure(OUT header...): OUT = "relative;absolute" pairs of the headers and the
# project headers they include, transitively. Edits to them re-run the scan at configure time.
function(semap_header_closure out)
  set(pending ${ARGN})
  set(seen)
  set(result)
  while(pending)
    list(POP_FRONT pending header)
    if(header IN_LIST seen)
      continue()
    endif()
    list(APPEND seen ${header})
    set(file)
    foreach(root ${PROJECT_SOURCE_DIR}/engine ${PROJECT_SOURCE_DIR}/shaders ${PROJECT_BINARY_DIR}/generated)
      if(EXISTS ${root}/${header})
        set(file ${root}/${header})
        break()
      endif()
    endforeach()
    if(NOT file)
      continue()  # a header of another package
    endif()
    list(APPEND result ${header} ${file})
    set_property(DIRECTORY ${PROJECT_SOURCE_DIR} APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${file})
    file(STRINGS ${file} includes REGEX "^[ \t]*#[ \t]*include[ \t]*\"[^\"]+\"")
    foreach(line IN LISTS includes)
      string(REGEX REPLACE "^[ \t]*#[ \t]*include[ \t]*\"([^\"]+)\".*$" "\\1" included "${line}")
      list(APPEND pending ${included})
    endforeach()
  endwhile()
  set(${out} ${result} PARENT_SCOPE)
endfunction()

semap_header_closure(semap_headers ${SEMAP_PUBLIC_HEADERS})
while(semap_headers)
  list(POP_FRONT semap_headers relative absolute)
  get_filename_component(folder ${relative} DIRECTORY)
  install(FILES ${absolute} DESTINATION ${SEMAP_INSTALL_INCLUDEDIR}/${folder} COMPONENT semap_development)
endwhile()

# The headers keep their layer folders under include/semap, one root for all layers.
target_include_directories(semap INTERFACE $<INSTALL_INTERFACE:${SEMAP_INSTALL_INCLUDEDIR}>)
get_property(semap_layers GLOBAL PROPERTY SEMAP_LAYERS)
install(TARGETS semap ${semap_layers} semap_shaders EXPORT semapTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT semap_development)
install(TARGETS semap_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT semap_runtime)
install(EXPORT semapTargets NAMESPACE semap:: DESTINATION ${SEMAP_INSTALL_CMAKEDIR} COMPONENT semap_development)

# What the config file must find again: the libraries libsemap.a links.
set(SEMAP_WITH_OPENNI2 ${SEMAP_OPENNI2_FOUND})
configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/semapConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/semapConfig.cmake INSTALL_DESTINATION ${SEMAP_INSTALL_CMAKEDIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/semapConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/semapConfig.cmake ${PROJECT_BINARY_DIR}/semapConfigVersion.cmake
        DESTINATION ${SEMAP_INSTALL_CMAKEDIR} COMPONENT semap_development)
