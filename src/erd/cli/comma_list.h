// File: cli/comma_list.h
//
// The comma-separated values of a flag ("--model a,b,c", "--lstm 1000,1000"), empty items
// dropped.
#pragma once

#include <string_view>
#include <string>
#include <vector>

namespace erd::cli {

std::vector<std::string> split_commas(std::string_view list);

}  // namespace erd::cli
