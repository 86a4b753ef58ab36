#include "slagdem/io/csv.hpp"

namespace slagdem::io {

namespace {
bool blank(char c) { return c == ' ' || c == '\t' || c == '\r'; }
}  // namespace

std::vector<std::string> split_csv_line(std::string_view line) {
  std::vector<std::string> out;
  std::size_t i = 0;
  while (i < line.size() && blank(line[i])) ++i;
  if (i == line.size()) return out;
  while (true) {
    std::string cell;
    while (i < line.size() && blank(line[i])) ++i;
    if (i < line.size() && line[i] == '"') {
      for (++i; i < line.size(); ++i) {
        if (line[i] != '"') cell += line[i];
        else if (i + 1 < line.size() && line[i + 1] == '"') cell += '"', ++i;
        else break;
      }
      if (i < line.size()) ++i;  // the closing quote
      while (i < line.size() && line[i] != ',') ++i;
    } else {
      const std::size_t b = i;
      while (i < line.size() && line[i] != ',') ++i;
      std::size_t e = i;
      while (e > b && blank(line[e - 1])) --e;
      cell.assign(line.substr(b, e - b));
    }
    out.push_back(std::move(cell));
    if (i >= line.size()) break;
    ++i;  // the comma; a cell follows (empty at the end of the line)
  }
  return out;
}

}  // namespace slagdem::io
