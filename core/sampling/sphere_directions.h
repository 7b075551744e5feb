// Uniform point sets on the unit sphere: the D candidate tool directions over which visibility
// maps are sampled (Tang & Liu 2005, §3.2: V(p) as a region of the sphere S). Used by
// core/visibility (maps and cones) and core/plan.
#ifndef SETUP_PLANNER_CORE_SAMPLING_SPHERE_DIRECTIONS_H_
#define SETUP_PLANNER_CORE_SAMPLING_SPHERE_DIRECTIONS_H_

#include <vector>

#include "core/common/vec3.h"

namespace sp {

// D >= 1 unit vectors of the spherical Fibonacci lattice (golden-angle spiral): near-uniform,
// equal-area bands, deterministic. Point i has z = 1 - (2 i + 1) / D. D <= 0 returns an empty set.
// Spacing between neighbours is about sqrt(4 pi / D) radians.
std::vector<Vec3> SphereDirections(int count);

// For each point of `directions`, the indices of its k nearest other points (by angle), nearest
// first; ties by index. O(D^2 k): meant for D up to a few thousand, computed once per run.
std::vector<std::vector<int>> NearestDirections(const std::vector<Vec3>& directions, int k);

}  // namespace sp

#endif  // SETUP_PLANNER_CORE_SAMPLING_SPHERE_DIRECTIONS_H_
