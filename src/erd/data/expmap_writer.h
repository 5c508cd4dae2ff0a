// File: data/expmap_writer.h
//
// Writes motion in the exp-map text layout the reader reads: one frame per line, values
// separated by commas, 7 decimals as in the Human3.6M release, C locale. Together with
// io::write_file_atomic this is how `erd predict` and `erd generate` save their output, so
// the result can be fed back to erd or to the reference Python code.
#pragma once

#include <string>

#include "erd/core/frames.h"

namespace erd::data {

std::string format_expmap_text(const Frames& frames, int decimals = 7);

}  // namespace erd::data
