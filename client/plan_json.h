// JSON form of a SetupPlan for `setup-planner plan --json` (schema: docs/USAGE.md).
#ifndef SETUP_PLANNER_CLIENT_PLAN_JSON_H_
#define SETUP_PLANNER_CLIENT_PLAN_JSON_H_

#include <string>
#include <vector>

#include "core/plan/setup_plan.h"
#include "nlohmann/json.hpp"

namespace sp::cli {

// Large integer arrays kept out of an nlohmann tree: the tree holds a placeholder string for
// each, and Dump writes the text j.dump(1) would give with the arrays in place. At a million
// faces the arrays as JSON values cost more time and memory than the rest of the document.
class SplicedArrays {
 public:
  // A placeholder for `values`, which must outlive Dump.
  nlohmann::json Hold(const std::vector<int32_t>& values);
  // j.dump(1) with every placeholder replaced. False (and `out` unspecified) when some
  // placeholder does not occur exactly once, e.g. a string of the document spells one: then
  // build the document without placeholders.
  bool Dump(const nlohmann::json& j, std::string* out) const;

 private:
  std::vector<const std::vector<int32_t>*> arrays_;
};

// With `arrays`, the per-face lists (face_setup, patch and exclusive faces, unreachable faces)
// are placeholders held by it.
nlohmann::json PlanJson(const SetupPlan& plan, const PlanOptions& options, SplicedArrays* arrays = nullptr);
// The readable summary printed by default.
std::string PlanSummary(const SetupPlan& plan, const PlanOptions& options, const std::string& mesh_name);

}  // namespace sp::cli

#endif  // SETUP_PLANNER_CLIENT_PLAN_JSON_H_
