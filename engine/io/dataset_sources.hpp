// NYU Depth v2 raw dumps, SUN RGB-D frame folders and single colour+depth frames.
#pragma once

#include "io/frame_source.hpp"

namespace semap::io {

// NYU raw dump folder: r-<time>-<n>.ppm colour and d-<time>-<n>.pgm raw disparity, associated by
// the times in the file names. The raw depth is not registered to colour (as in the dump).
std::unique_ptr<FrameSource> open_nyu_dump(const std::filesystem::path& dir, const SourceOptions& options);
// SUN RGB-D frame folder: image/*.jpg, depth/*.png (bit-rotated millimetres), intrinsics.txt
// (3x3 row-major). Colour and depth are paired in sorted file-name order.
std::unique_ptr<FrameSource> open_sun_frame(const std::filesystem::path& dir, const SourceOptions& options);
// One colour image with its depth beside it ("X_color.png" + "X_depth.png", "NYU_color.ppm" +
// "NYU_depth.pgm", ...). The depth encoding comes from the options, else from the name: a .pgm
// is NYU disparity, a name with "sun" SUN's rotated millimetres, anything else scaled uint16.
std::unique_ptr<FrameSource> open_single_frame(const std::filesystem::path& colour, const SourceOptions& options);

}  // namespace semap::io
