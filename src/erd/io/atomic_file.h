// File: io/atomic_file.h
//
// Writes a file so that a reader (or a crash) never sees half of it, in the sequence of
// docs/spec/formats.md 1.6: a temporary file in the same directory (O_CLOEXEC, mode 0644), every
// write, fchmod, fsync and close checked, a rename over the target, and an fsync of the
// directory so that the rename itself survives a power cut. On any error the temporary
// file is removed and the old target stays intact. Creates missing parent directories.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

namespace erd::io {

void write_file_atomic(const std::filesystem::path& path, std::string_view content);

// The last steps of the same sequence for a temporary file another program wrote (ffmpeg's
// MP4): fsync it, rename it over `path`, fsync the directory. On error the temporary file is
// removed and kIo thrown.
void commit_file_atomic(const std::filesystem::path& temporary, const std::filesystem::path& path);

// The whole of a binary file (model files, numpy arrays). A missing file is kNotFound, a
// directory or an unreadable or short file kIo, each naming the path.
std::string read_file_bytes(const std::filesystem::path& path);

}  // namespace erd::io
