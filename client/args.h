// Minimal command-line parsing for the subcommands of `setup-planner`: `--name value`,
// `--name=value`, boolean switches, repeated options and positional arguments. Unknown options
// and missing values are errors that name the option.
#ifndef SETUP_PLANNER_CLIENT_ARGS_H_
#define SETUP_PLANNER_CLIENT_ARGS_H_

#include <map>
#include <set>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"

namespace sp::cli {

struct OptionSpec {
  std::set<std::string> with_value;  // e.g. "tool-radius"
  std::set<std::string> switches;    // e.g. "json"
};

class Args {
 public:
  static absl::StatusOr<Args> Parse(const std::vector<std::string>& argv, const OptionSpec& spec);

  const std::vector<std::string>& positional() const { return positional_; }
  bool Has(const std::string& name) const { return values_.count(name) || switches_.count(name); }
  // Last value given for `name`.
  std::string Get(const std::string& name, const std::string& fallback = "") const;
  std::vector<std::string> GetAll(const std::string& name) const;

  absl::StatusOr<double> GetDouble(const std::string& name, double fallback) const;
  absl::StatusOr<int64_t> GetInt(const std::string& name, int64_t fallback) const;

 private:
  std::vector<std::string> positional_;
  std::map<std::string, std::vector<std::string>> values_;
  std::set<std::string> switches_;
};

}  // namespace sp::cli

#endif  // SETUP_PLANNER_CLIENT_ARGS_H_
