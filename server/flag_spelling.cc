#include "server/flag_spelling.h"

#include <algorithm>
#include <cctype>
#include <cstddef>

namespace sp::server {

std::vector<std::string> UnderscoreFlagNames(const std::vector<std::string>& args) {
  std::vector<std::string> out = args;
  for (size_t i = 1; i < out.size(); ++i) {
    std::string& arg = out[i];
    if (arg == "--") break;
    if (arg.size() < 2 || arg[0] != '-') continue;
    // A negative number as a value ("--x -1") has a digit after the dash: not a flag name.
    const size_t name_begin = arg[1] == '-' ? 2 : 1;
    if (name_begin >= arg.size() || !std::isalpha(static_cast<unsigned char>(arg[name_begin]))) continue;
    const size_t name_end = std::min(arg.find('='), arg.size());
    std::replace(arg.begin() + static_cast<std::ptrdiff_t>(name_begin),
                 arg.begin() + static_cast<std::ptrdiff_t>(name_end), '-', '_');
  }
  return out;
}

}  // namespace sp::server
