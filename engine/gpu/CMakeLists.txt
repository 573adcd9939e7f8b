target_sources(semap PRIVATE
  buffer.cpp
  command_stream.cpp
  context.cpp
  embedded_spirv.cpp
  kernel.cpp
  one_shot.cpp
  reduce.cpp
  stage_statistics.cpp
  timeline.cpp
  vk_check.cpp)
