// Value types of the plan stage: what a caller asks for (PlanOptions) and what it gets back
// (SetupPlan). The pipeline in plan_setups.h fills them; the CLI and the server only convert them.
// Lengths are in the mesh's units, angles in radians.
#ifndef SETUP_PLANNER_CORE_PLAN_SETUP_PLAN_H_
#define SETUP_PLANNER_CORE_PLAN_SETUP_PLAN_H_

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/common/vec3.h"
#include "core/plan/part_frame.h"
#include "core/visibility/tool.h"  // ToolSpec

namespace sp {

enum class ClusterMethod { kKMeans, kGeodesicGrid };
enum class MhpAlgorithm { kSweep, kBruteForce };

struct PlanOptions {
  ToolSpec tool;
  int setups = 2;            // K >= 1 setup directions (ignored with auto_setups)
  bool auto_setups = false;  // the fewest setups (<= kMaxSetups) that reach everything reachable
  int alternatives = 0;      // report the N best distinct plans, this one first (0..kMaxAlternatives)
  int clusters = 0;          // m normal clusters; 0 = the measured default
  ClusterMethod cluster_method = ClusterMethod::kKMeans;
  int directions = 0;     // D sampled directions per visibility map; 0 = default
  int samples = 0;        // W surface samples; 0 = auto (kAutoSampleLimit in plan_setups.h)
  uint64_t seed = 1;      // seeds every random choice; same seed, same answer
  double stepover = 0.0;  // > 0: report scallop heights for this stepover
  bool refine = true;     // locally refine directions to raise served quality Q
  MhpAlgorithm algorithm = MhpAlgorithm::kSweep;
};

struct Patch {
  int64_t face_count = 0;
  double area = 0.0;
  std::vector<int32_t> faces;  // edge-connected faces of one setup, ascending
};

struct Setup {
  Vec3 direction;                      // unit tool axis, part -> spindle
  std::array<double, 9> rotation{};    // row-major R with R * direction = +Z
  std::array<double, 4> quaternion{};  // (w, x, y, z) of the same rotation
  int64_t face_count = 0;
  double area = 0.0;
  double mean_angle = 0.0;  // area-weighted angle between face normals and direction
  double max_angle = 0.0;
  double max_scallop_height = 0.0;  // with stepover > 0
  std::vector<Patch> patches;       // largest first
  // The part axis (+X, -X, +Y, -Y, +Z, -Z of SetupPlan::part_frame, the part's own frame)
  // nearest to `direction`, and the angle between them: 0 means the part sits square in a vise.
  std::string nearest_axis;
  double axis_angle = 0.0;
  // Along a part axis or the normal of one of the part's largest planar regions (docs/MHP.md).
  bool frame_direction = false;
  // Faces this setup reaches and no other setup of the plan does: why the setup is needed.
  int64_t exclusive_face_count = 0;
  double exclusive_area = 0.0;
  std::vector<int32_t> exclusive_faces;  // ascending
};

// One plan of a ranking (SetupPlan::alternatives): its directions and exact face-level scores.
struct PlanAlternative {
  std::vector<Vec3> directions;
  std::vector<std::string> nearest_axes;  // per direction, as Setup::nearest_axis
  std::vector<double> axis_angles;        // per direction, radians
  int frame_directions = 0;               // how many directions are frame directions
  double assigned_area = 0.0;
  double coverage = 0.0;        // assigned_area / total_area
  double served_quality = 0.0;  // Q
};

// One weighted normal of the Gaussian image handed to MHP, with the setup it was given.
// objective = sum of weight * (setups[setup].direction . normal) over the clusters with setup >= 0.
struct GaussCluster {
  Vec3 normal;
  double weight = 0.0;  // summed sample area
  int32_t setup = -1;   // final setup whose N is in its dual with largest N . n; -1: none
};

struct StageTiming {
  std::string stage;
  double seconds = 0.0;
};

struct PlanStats {
  int64_t faces = 0;
  int64_t valid_faces = 0;
  int64_t samples = 0;
  int64_t clusters = 0;
  int64_t directions = 0;
  int64_t rays = 0;
  std::vector<StageTiming> timings;
};

inline constexpr int32_t kUnassignedFace = -1;
inline constexpr int32_t kInvalidFace = -2;

struct SetupPlan {
  std::vector<Setup> setups;
  // The part's own axes in the file's coordinates (part_frame.h): what nearest_axis names and
  // the frame directions are taken from.
  PartFrame part_frame;
  // #F: setup index per input face, kUnassignedFace, or kInvalidFace (degenerate/duplicate).
  std::vector<int32_t> face_setup;
  // #F with stepover > 0, else empty: scallop height of each assigned face (0 otherwise).
  std::vector<double> face_scallop_height;
  // E of the paper on the clusters for the final directions: each cluster counts with the setup
  // of largest N . n among those whose N lies in its dual; none: it adds nothing (setup -1).
  double objective = 0.0;
  double served_quality = 0.0;  // Q = sum over faces of area * max_{setups reaching it} N.n
  double total_area = 0.0;
  double assigned_area = 0.0;
  double coverage = 0.0;          // assigned_area / total_area
  double unreachable_area = 0.0;  // area of faces no direction can reach with this tool
  double reachable_area = 0.0;    // total_area - unreachable_area
  std::vector<int32_t> unreachable_faces;
  // The directions chosen before local refinement (equal to `setups` directions when refine is off
  // or when the refined directions lost the ranking).
  std::vector<Vec3> unrefined_directions;
  double unrefined_served_quality = 0.0;
  double unrefined_coverage = 0.0;
  bool mhp_feasible = true;  // false: no split had non-empty duals (see mhp_note)
  std::string mhp_note;      // why, and what the planner did instead
  std::vector<GaussCluster> clusters;
  // Why these directions won (coverage, Q and frame preference of docs/MHP.md).
  std::string selection_note;
  // With PlanOptions::alternatives = N: the N best distinct plans (some direction more than
  // kDistinctPlanAngle apart), best first; the first is this plan.
  std::vector<PlanAlternative> alternatives;
  PlanStats stats;
};

}  // namespace sp

#endif  // SETUP_PLANNER_CORE_PLAN_SETUP_PLAN_H_
