// Visibility maps V(p) of surface samples over a uniform set of D sphere directions, with
// optional adaptive refinement near the boundary between accessible and blocked directions
// (Tang & Liu 2005, §3.2, Fig. 3: V(p) as a region of the sphere). Pipeline stage
// SurfaceSamples -> Accessibility; the cones of visibility_cone.h are fitted to these maps.
#ifndef SETUP_PLANNER_CORE_VISIBILITY_VISIBILITY_MAP_H_
#define SETUP_PLANNER_CORE_VISIBILITY_VISIBILITY_MAP_H_

#include <cstdint>
#include <vector>

#include "absl/status/statusor.h"
#include "core/common/stop_token.h"
#include "core/common/vec3.h"
#include "core/sampling/surface_samples.h"
#include "core/visibility/accessibility_oracle.h"

namespace sp {

struct VisibilityMapOptions {
  int directions = 256;       // D base directions (spherical Fibonacci lattice), >= 1
  int refine_levels = 0;      // bisection steps on each accessible/blocked neighbour pair, 0..16
  int refine_neighbours = 6;  // neighbours per base direction that define those pairs, 1..32
};

// The D base directions and their nearest-neighbour graph, built once and shared by every map.
class DirectionSet {
 public:
  // count >= 1 directions from SphereDirections(count); `neighbours` nearest per direction.
  DirectionSet(int count, int neighbours);
  // The same lattice turned into the frame (x, y, z) (orthonormal, right-handed): direction i is
  // x l.x + y l.y + z l.z for the lattice's l, with the same neighbours. A part's own frame makes
  // the set turn with the part (exactly the lattice for the file's axes).
  DirectionSet(int count, int neighbours, const Vec3& x, const Vec3& y, const Vec3& z);
  const std::vector<Vec3>& directions() const { return directions_; }
  const std::vector<std::vector<int>>& neighbours() const { return neighbours_; }
  // Normalized(directions()[i]): what the oracle computes from each direction, made once.
  const std::vector<Vec3>& units() const { return units_; }
  int size() const { return static_cast<int>(directions_.size()); }

 private:
  std::vector<Vec3> directions_;
  std::vector<Vec3> units_;
  std::vector<std::vector<int>> neighbours_;
};

struct VisibilityMap {
  std::vector<uint64_t> bits;               // ceil(D / 64) words; bit i = base direction i
  std::vector<Vec3> refined_directions;     // directions added by refinement (unit)
  std::vector<uint8_t> refined_accessible;  // 1 if the refined direction is accessible
  bool start_clear = true;                  // false: the t = 0 ball overlaps the part

  bool Accessible(int i) const { return (bits[i >> 6] >> (i & 63)) & 1u; }
  // Accessible sampled directions, base and refined.
  int64_t AccessibleCount() const;
  bool AccessibleFromNowhere() const { return AccessibleCount() == 0; }
};

// The map of one point (p, unit normal n). Thread-safe; cost about D/2 rays plus
// refine_levels rays per boundary pair. Precondition: options validated (see below).
VisibilityMap ComputeVisibilityMap(const AccessibilityOracle& oracle, const Vec3& point, const Vec3& normal,
                                   const DirectionSet& directions, const VisibilityMapOptions& options);

// Maps of all samples (#S), computed in parallel with oneTBB; element s belongs to sample s and
// does not depend on scheduling. Errors: InvalidArgument for options out of range (naming the
// field) or a DirectionSet whose size differs from options.directions; Cancelled /
// DeadlineExceeded from `stop`, polled between chunks of samples.
absl::StatusOr<std::vector<VisibilityMap>> ComputeVisibilityMaps(const AccessibilityOracle& oracle,
                                                                 const SurfaceSamples& samples,
                                                                 const DirectionSet& directions,
                                                                 const VisibilityMapOptions& options,
                                                                 const StopToken& stop = {});

// InvalidArgument naming the field, or OK.
absl::Status ValidateVisibilityMapOptions(const VisibilityMapOptions& options);

}  // namespace sp

#endif  // SETUP_PLANNER_CORE_VISIBILITY_VISIBILITY_MAP_H_
