// File: io/video.h
//
// MP4 video (H.264, yuv420p: what browsers, players and slides accept) from a sequence of
// Images, through Debian's `ffmpeg` program: raw RGB frames go to its stdin, so erd needs no
// codec library at build time. The file appears atomically (ffmpeg writes a temporary in the
// same folder, then it is renamed). Odd sizes are padded to even ones, as yuv420p requires.
//
//   io::write_mp4("walk.mp4", frames, 25.0);
#pragma once

#include <filesystem>
#include <vector>

#include "erd/io/image.h"

namespace erd::io {

// Throws kNotFound when ffmpeg is not installed (naming the package), kInvalidArgument for no
// frames or frames of different sizes, kIo when ffmpeg fails (with the end of its message).
void write_mp4(const std::filesystem::path& path, const std::vector<Image>& frames, double fps);

}  // namespace erd::io
