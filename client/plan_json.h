// JSON form of a SetupPlan for `setup-planner plan --json` (schema: docs/USAGE.md).
#ifndef SETUP_PLANNER_CLIENT_PLAN_JSON_H_
#define SETUP_PLANNER_CLIENT_PLAN_JSON_H_

#include <string>

#include "core/plan/setup_plan.h"
#include "nlohmann/json.hpp"

namespace sp::cli {

nlohmann::json PlanJson(const SetupPlan& plan, const PlanOptions& options);
// The readable summary printed by default.
std::string PlanSummary(const SetupPlan& plan, const PlanOptions& options, const std::string& mesh_name);

}  // namespace sp::cli

#endif  // SETUP_PLANNER_CLIENT_PLAN_JSON_H_
