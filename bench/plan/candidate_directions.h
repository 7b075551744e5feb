// Candidate tool directions for the exhaustive reference (bench/plan, docs/QUALITY.md): the part's
// coordinate axes, the normals of its large planar regions, and an evenly spread set. The
// reference scores every pair of them exactly; it is the check of core/plan, never part of it.
#ifndef SETUP_PLANNER_BENCH_PLAN_CANDIDATE_DIRECTIONS_H_
#define SETUP_PLANNER_BENCH_PLAN_CANDIDATE_DIRECTIONS_H_

#include <vector>

#include "core/common/vec3.h"
#include "core/mesh/triangle_mesh.h"

namespace sp::reference {

struct CandidateOptions {
  int spread = 300;                    // spherical Fibonacci directions (core/sampling), >= 0
  double planar_area_fraction = 0.01;  // a shared face normal needs this fraction of the area
  int max_planar = 24;                 // at most this many planar normals, largest area first
  // Great circles perpendicular to each frame direction, sampled every this many degrees (0 = none):
  // a wall with normal n is reached only from d . n >= 0, so the directions that graze a family of
  // parallel walls (e.g. both sides of a slot) lie exactly on such a circle, which an evenly spread
  // set misses.
  double circle_step_deg = 5.0;
  double duplicate_angle_rad = 1e-6;  // a candidate this close to an earlier one is dropped
};

// In this order: +X, -X, +Y, -Y, +Z, -Z; then the unit normals shared (within 1e-6 rad) by faces
// of at least `planar_area_fraction` of the area of `valid` faces (#F flags, empty = all),
// largest first (these are FrameDirections); then the great circle perpendicular to each of them
// (once per +-pair); then SphereDirections(spread). Deterministic; duplicates removed, the
// earlier kept (so the axes stay exact).
// The part's own frame: the first part of CandidateDirections (axes and planar normals), whose
// directions need no angle plate or sine vise (docs/QUALITY.md, "frame pair").
std::vector<Vec3> FrameDirections(const TriangleMesh& mesh, const std::vector<bool>& valid,
                                  const CandidateOptions& options = {});

std::vector<Vec3> CandidateDirections(const TriangleMesh& mesh, const std::vector<bool>& valid,
                                      const CandidateOptions& options = {});

// Angle in radians from `d` (unit) to the nearest of +-X, +-Y, +-Z.
double AxisAngle(const Vec3& d);

}  // namespace sp::reference

#endif  // SETUP_PLANNER_BENCH_PLAN_CANDIDATE_DIRECTIONS_H_
