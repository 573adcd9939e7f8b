// The options of the programs that run the pipeline over an input (`semap run`, `eval`, `bench`)
// and of the Python module's Pipeline (its `config`): which input, which device, and the
// runner's and pipeline's settings, read from a command line and a config file with errors that
// name the option; and the input they choose, opened.
#pragma once

#include "io/frame_source.hpp"
#include "options/args.hpp"
#include "pipeline/runner.hpp"

#include <memory>
#include <optional>
#include <string>

namespace semap::cli {

// The embedded default input: a synthetic room rendered on the fly (a room the shipped CNN
// never saw in training), 300 frames.
inline constexpr long kDefaultSeed = 101;
inline constexpr long kDefaultFrames = 300;

struct SessionDefaults {
  std::size_t eval_every = 1;
  std::size_t progress_every = 10;
  long warmup = 5;
};

struct SessionOptions {
  std::optional<std::string> sequence;  // a path or synth[:SEED]; none (and no --openni): the default room
  std::optional<std::string> openni;    // "" first device, a URI or an .oni file
  long frames = 0, start = 0, seed = kDefaultSeed;
  std::string device;
  // --depth-registered yes|no: overrides what the input says about its depth's registration to
  // colour (io::SourceOptions::depth_registered); auto (none): the input's own.
  std::optional<bool> depth_registered;
  bool validation = false, quiet = false;
  std::size_t progress_every = 10;
  pipeline::RunnerConfig runner;

  bool embedded_default() const { return !sequence && !openni; }
  // A short name of the input for default folder names: run-default, the folder's name, openni.
  std::string input_name() const;
};

// Declares and reads the options of the run itself (pipeline::RunnerConfig): --mode, --model,
// --capacity, --label-capacity, --warmup, --eval-every, --max-bad-frames, --max-lost,
// --gt-poses, --stop-when-full.
pipeline::RunnerConfig read_runner_options(Args& args, const SessionDefaults& defaults = {});
// Declares and reads the shared options: the runner's, and those of the input, device and
// progress line (not the SEQUENCE positional: the command declares it last, after its own
// options). --config must have been loaded before.
SessionOptions read_session_options(Args& args, const SessionDefaults& defaults = {});
// Declares --openni and SEQUENCE and stores them (call after every other declaration).
void read_input(Args& args, SessionOptions& options);
// Checks combinations once every option is read (after Args::finish).
void check_runner_options(const std::string& command, const pipeline::RunnerConfig& runner);
void check_session_options(const std::string& command, const SessionOptions& options);

// --depth-registered auto|yes|no: nullopt for auto (the input's own), else the override.
std::optional<bool> read_depth_registered(Args& args);
// Whether `sequence` names a synthetic room: "synth" or "synth:SEED".
bool is_synth(const std::string& sequence);
// The input the options name: --openni, SEQUENCE ("synth" takes --seed; a synthetic room has
// kDefaultFrames frames unless --frames says otherwise), else the default room; --start and
// --frames go into `source_options`.
std::unique_ptr<io::FrameSource> open_input(const SessionOptions& options, io::SourceOptions source_options);

}  // namespace semap::cli
