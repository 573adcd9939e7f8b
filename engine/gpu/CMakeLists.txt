target_sources(semap PRIVATE
  buffer.cpp
  command_stream.cpp
  context.cpp
  device_choice.cpp
  embedded_spirv.cpp
  instance.cpp
  kernel.cpp
  one_shot.cpp
  pipeline_cache.cpp
  reduce.cpp
  stage_statistics.cpp
  timeline.cpp
  vk_check.cpp)
