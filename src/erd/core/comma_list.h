// File: core/comma_list.h
//
// The comma-separated values of a flag ("--model a,b,c", "--lstm 1000,1000"), empty items
// dropped; and names joined for a message ("walking, eating, smoking").
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace erd {

std::vector<std::string> split_commas(std::string_view list);
std::string join_commas(const std::vector<std::string>& names);  // ", " between them

}  // namespace erd
