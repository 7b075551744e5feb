// The input options every command that reads a part shares (--weld-tolerance, and for STEP
// --deflection, --angular-deflection, --solid, --all-solids), parsed and validated in one place,
// and the JSON / text forms of what the reader found (unit, solids, B-rep faces).
#ifndef SETUP_PLANNER_CLIENT_PART_OPTIONS_H_
#define SETUP_PLANNER_CLIENT_PART_OPTIONS_H_

#include <set>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "client/args.h"
#include "core/cad/cad_face_results.h"
#include "core/cad/load_part.h"
#include "nlohmann/json.hpp"

namespace sp::cli {

// Names to add to a command's OptionSpec.
const std::set<std::string>& PartOptionsWithValue();  // weld-tolerance, deflection, angular-deflection, solid
const std::set<std::string>& PartOptionSwitches();    // all-solids

// InvalidArgument naming the option when a value is malformed or out of range.
absl::StatusOr<PartLoadOptions> ParsePartLoadOptions(const Args& args);

// {"format", "unit", "unit_mm", "topology", "cad_faces", "solids": [...], "planned_solids",
//  "deflection", "angular_deflection_deg", "faces_without_triangles", "note"}.
nlohmann::json PartSourceJson(const PartSource& source);
// [{"name": "Face12", "setup": s, "split": b, "area": a, "triangles": n, "area_per_setup": [...],
//   "unassigned_area": u}, ...] (setup is 0-based like the JSON's setup indices; -1 = none).
nlohmann::json CadFacesJson(const std::vector<CadFaceResult>& faces);
// Lines for the text summary: the unit, what was planned, and one line per B-rep face.
std::string PartSourceSummary(const PartSource& source);
std::string CadFacesSummary(const std::vector<CadFaceResult>& faces);

}  // namespace sp::cli

#endif  // SETUP_PLANNER_CLIENT_PART_OPTIONS_H_
