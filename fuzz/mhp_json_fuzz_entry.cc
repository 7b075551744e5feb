#include <algorithm>
#include <cmath>
#include <string>

#include "client/mhp_instance_json.h"
#include "core/common/status_macros.h"
#include "core/mhp/mhp.h"
#include "fuzz/fuzz_entry_points.h"

namespace sp::fuzz {
namespace {

// Largest instance also solved: the brute force is O(m^3 e) and every input must stay fast.
constexpr size_t kMaxSolvedNormals = 6;

void CheckSides(const MhpInstance& instance, const MhpSolution& solution) {
  std::vector<int> seen(instance.normals.size(), 0);
  for (const MhpSide& side : solution.sides) {
    SP_CHECK(IsFinite(side.direction));
    for (int i : side.members) {
      SP_CHECK(i >= 0 && i < static_cast<int>(seen.size()));
      ++seen[i];
    }
  }
  SP_CHECK(std::all_of(seen.begin(), seen.end(), [](int n) { return n == 1; }));
}

}  // namespace

void FuzzMhpJson(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  absl::StatusOr<MhpInstance> instance = cli::ParseMhpInstanceJson(text, "fuzz.json");
  if (!instance.ok()) {
    SP_CHECK(instance.status().code() == absl::StatusCode::kInvalidArgument);
    return;
  }
  if (instance->normals.size() > kMaxSolvedNormals) return;
  absl::StatusOr<MhpSolution> sweep = SolveMhpSweep(*instance);
  absl::StatusOr<MhpSolution> brute = SolveMhpBruteForce(*instance);
  SP_CHECK(sweep.ok() && brute.ok());
  SP_CHECK(sweep->feasible == brute->feasible);
  if (!sweep->feasible) return;
  CheckSides(*instance, *sweep);
  CheckSides(*instance, *brute);
  SP_CHECK(std::isfinite(sweep->objective));
  // Both are exact searches over the same candidates: E agrees up to rounding of the sums.
  double scale = 1.0;
  for (size_t i = 0; i < instance->normals.size(); ++i) {
    scale += instance->weights.empty() ? 1.0 : std::abs(instance->weights[i]);
  }
  SP_CHECK(std::abs(sweep->objective - brute->objective) <= 1e-9 * scale);
}

}  // namespace sp::fuzz
