#include <cstdio>
#include <map>

#include "client/command.h"
#include "core/common/field_error.h"

namespace sp::cli {

std::string CliFlagName(absl::string_view core_name) {
  static const auto* const kFlags = new std::map<std::string, std::string, std::less<>>{
      {"tool.radius", "--tool-radius"},
      {"tool.length", "--tool-length"},
      {"tool.holder_radius", "--holder-radius"},
      {"setups", "--setups"},
      {"alternatives", "--alternatives"},
      {"clusters", "--clusters"},
      {"directions", "--directions"},
      {"samples", "--samples"},
      {"stepover", "--stepover"},
      {"step.deflection", "--deflection"},
      {"step.angular_deflection_deg", "--angular-deflection"},
      {"step.solid", "--solid"},
      {"step.all_solids", "--all-solids"},
  };
  const auto it = kFlags->find(core_name);
  return it == kFlags->end() ? std::string(core_name) : it->second;
}

int ReportError(const std::string& command, const absl::Status& status) {
  const std::string message(SpellFields(status, CliFlagName).message());
  std::fprintf(stderr, "setup-planner %s: %s\n", command.c_str(), message.c_str());
  switch (status.code()) {
    case absl::StatusCode::kInvalidArgument:
    case absl::StatusCode::kNotFound:
    case absl::StatusCode::kOutOfRange:
      return 2;
    default:
      return 1;
  }
}

}  // namespace sp::cli
