#pragma once
// The animation of `gannet render`'s frames: an MP4 with ffmpeg, else a GIF with ImageMagick.

#include <cstddef>
#include <filesystem>

namespace gannet::postproc {

/// The k-th frame's file in `dir`: frame_00000.png, frame_00001.png, ...
std::filesystem::path frame_file(const std::filesystem::path& dir, std::size_t k);

/// Writes dir/animation.mp4 from the `frames` frames frame_file(dir, 0...) atomically: ffmpeg,
/// libx264, yuv420p, 25 fps, its index first (-movflags +faststart) so that a browser plays it
/// as it loads; without ffmpeg, dir/animation.gif with ImageMagick's convert. Returns the file
/// written, or an empty path after a warning on stderr (no program, or it failed).
std::filesystem::path write_animation(const std::filesystem::path& dir, std::size_t frames);

}  // namespace gannet::postproc
