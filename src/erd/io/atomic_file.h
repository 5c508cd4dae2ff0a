// File: io/atomic_file.h
//
// Writes a file so that a reader (or a crash) never sees half of it: the content goes to
// a temporary file in the same directory, is flushed to disk, and is renamed over the
// target. Creates missing parent directories.
#pragma once

#include <filesystem>
#include <string_view>

namespace erd::io {

void write_file_atomic(const std::filesystem::path& path, std::string_view content);

}  // namespace erd::io
