// The one reader of the comma-separated tables slagdem reads (particle files, energy.csv,
// wall_impacts.csv, the analyses' metrics.csv): a line split into its cells.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace slagdem::io {

// The cells of one line. A cell may be quoted ("a, b"; "" is a quote inside quotes); around an
// unquoted cell, spaces, tabs and a carriage return (a file written on Windows) are dropped. A
// trailing comma gives an empty last cell; a line of blanks only has no cells.
std::vector<std::string> split_csv_line(std::string_view line);

}  // namespace slagdem::io
