// The pipeline of the pipeline tests: a synthetic room and a map and label table sized for a few
// frames, so that a test that runs the whole flow stays small.
#pragma once

#include "io/synth_source.hpp"
#include "pipeline/pipeline.hpp"

namespace semap::test {

inline io::SynthOptions small_room(std::uint64_t seed, std::size_t frames) {
  io::SynthOptions so;
  so.seed = seed;
  so.frames = frames;
  return so;
}

inline pipeline::PipelineConfig small_pipeline_config() {
  pipeline::PipelineConfig config;
  config.slam.map.capacity = 300000;
  config.semantic.fusion.label_capacity = 2048;
  return config;
}

}  // namespace semap::test
