// File: cli/run_log.h
//
// The CSV logs of a run folder (log.csv, validation.csv) when a killed run resumes: rows
// logged after its last checkpoint would be logged again, and a row cut by the kill would
// break the CSV, so they are trimmed to the checkpoint first.
#pragma once

#include <filesystem>

namespace erd::cli {

// Keeps the header and the complete rows whose first cell is at most `last`; rewrites the
// file atomically. A missing file is left missing.
void trim_log(const std::filesystem::path& path, long long last);

}  // namespace erd::cli
