#include <cstdio>

#include "client/command.h"

namespace sp::cli {

int ReportError(const std::string& command, const absl::Status& status) {
  std::fprintf(stderr, "setup-planner %s: %s\n", command.c_str(), std::string(status.message()).c_str());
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
