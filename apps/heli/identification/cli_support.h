// Small helpers shared by the identification subcommands: comma-separated lists and
// NAME=VALUE pairs from the command line, and the table of estimates printed to stdout.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "identification/output_error.h"

namespace heli {
namespace cli {

// "a,b,c" -> {a, b, c}; empty items are refused.
std::vector<std::string> SplitList(const std::string& text, const std::string& option);

// "name=value" -> (name, value); throws InputError naming the option.
std::pair<std::string, double> ParseNamedValue(const std::string& text, const std::string& option);

// "name=a:b" -> (name, a, b).
void ParseNamedPair(const std::string& text, const std::string& option, std::string* name, double* a, double* b);

// Prints estimates, output fit and warnings as a text table.
void PrintFit(const ident::OutputErrorResult& fit);

}  // namespace cli
}  // namespace heli
