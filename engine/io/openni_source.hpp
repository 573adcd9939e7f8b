// OpenNI2: a live device (the first found, or a URI) or an .oni recording, converted to the
// common Frame. Depth is registered to colour where the device supports it. Tested with the
// DummyDevice driver only; .oni playback is untested (recordings of the Dummy device made with
// openni::Recorder read back no frames here).
#pragma once

#include "io/frame_source.hpp"

namespace semap::io {

// `uri`: "" for the first device, a device URI (e.g. "Dummy" for Debian's DummyDevice driver),
// or an .oni file. Throws IoError with OpenNI's own message when nothing can be opened.
std::unique_ptr<FrameSource> open_openni(const std::string& uri, const SourceOptions& options);

// Whether this build has OpenNI2.
bool have_openni();

}  // namespace semap::io
