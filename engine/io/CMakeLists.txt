semap_layer(io DEPENDS gpu SOURCES
  contact_sheet.cpp
  dataset_sources.cpp
  file_list_source.cpp
  frame_source.cpp
  open_source.cpp
  openni_source.cpp
  prefetch_source.cpp
  synth_geometry.cpp
  synth_noise.cpp
  synth_palette.cpp
  synth_raycast.cpp
  synth_render.cpp
  synth_room.cpp
  synth_room_furniture.cpp
  synth_room_objects.cpp
  synth_room_shell.cpp
  synth_scene.cpp
  synth_source.cpp
  synth_trajectory.cpp
  tum_source.cpp)

# OpenNI2 (Debian libopenni2-dev): live devices and .oni playback. Without it the source reports
# that semap was built without OpenNI2.
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(SEMAP_OPENNI2 QUIET IMPORTED_TARGET GLOBAL libopenni2)
endif()
if(SEMAP_OPENNI2_FOUND)
  target_link_libraries(semap_io PRIVATE PkgConfig::SEMAP_OPENNI2)
  target_compile_definitions(semap_io PRIVATE SEMAP_HAVE_OPENNI2=1)
  message(STATUS "semap: OpenNI2 ${SEMAP_OPENNI2_VERSION} found")
else()
  message(STATUS "semap: OpenNI2 not found; the openni source will report it")
endif()
target_link_libraries(semap_io PUBLIC ${OpenCV_LIBS})
