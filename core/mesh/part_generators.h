// Parametric parts with known answers, for the demo, tests and benchmarks. Every part is a
// closed, consistently outward-oriented 2-manifold (units: millimetres by convention).
//   box          40 x 30 x 20 block (area 5200, volume 24000)
//   pocket_box   60 x 40 x 30 block with a 30 x 20 x 15 pocket opening at +Z
//   slot         60 x 40 x 30 block with a slot along Y, width `slot_width`, depth 15, at +Z
//   bowl         cylinder R 30, height 20, with a spherical cavity (radius 25, depth 15) at +Z
//   overhang     C-shape: base 60 x 40 x 10, wall at x < 10, top slab 60 x 40 x 10 at z 30..40;
//                the base's top (z = 10, x > 10) is hidden from +Z by the slab
//   pocket_hole  60 x 40 x 30 block with a 20 x 20 x 12 pocket opening at +Z (x 10..30, y 10..30)
//                and a square blind hole 14 x 14, 20 deep, opening at -Y (x 38..52, z 8..22):
//                the best pair of setups is exactly +Z and -Y (the hole's axis)
//   double_pocket  60 x 40 x 20 plate with a 30 x 20 x 8 pocket opening at +Z and the same
//                pocket opening at -Z (x 15..45, y 10..30; web z 8..12): the best pair is +-Z
//   sphere       icosphere of radius 20
//   torus        R = 20, r = 8, axis Z
#ifndef SETUP_PLANNER_CORE_MESH_PART_GENERATORS_H_
#define SETUP_PLANNER_CORE_MESH_PART_GENERATORS_H_

#include <functional>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "core/mesh/triangle_mesh.h"

namespace sp {

struct PartOptions {
  int resolution = 2;       // subdivision level: more, smaller triangles (1..7 sphere, 1..48 torus, 1..32 others)
  double slot_width = 4.0;  // only for "slot"
};

std::vector<std::string> PartNames();
// InvalidArgument for an unknown name or out-of-range options.
absl::StatusOr<TriangleMesh> MakePart(const std::string& name, const PartOptions& options = {});

// Why the answers of pocket_hole and double_pocket are exact (any ball radius below the openings'
// half width): each pocket or hole has four walls whose normals are +-u and +-v perpendicular to
// its axis a, and a wall with normal n is reachable only from directions with d . n >= 0, so all
// four walls of one opening are reached by one direction only when d = a (grazing, d . n = 0, is
// accessible; docs/ACCESSIBILITY.md). No direction but a enters the opening past its walls, and
// every outer face is reached from a or the other opening's axis (grazing for the sides). So the
// pair of the two axes reaches every face any direction reaches, and every other pair misses at
// least one wall.

// Building blocks, exposed for tests.
// Rectilinear voxel solid: cell (i, j, k) spans [xs[i], xs[i+1]] x ... and is solid when
// `solid(i, j, k)`. The boundary squares become two triangles each; corners are shared.
TriangleMesh VoxelSolid(const std::vector<double>& xs, const std::vector<double>& ys, const std::vector<double>& zs,
                        const std::function<bool(int, int, int)>& solid);
TriangleMesh Icosphere(double radius, int subdivisions);
TriangleMesh Torus(double major_radius, double minor_radius, int major_segments, int minor_segments);
// Surface of revolution about Z of the (r, z) polyline `profile`, whose first and last points lie
// on the axis (r = 0).
TriangleMesh Lathe(const std::vector<std::pair<double, double>>& profile, int segments);

}  // namespace sp

#endif  // SETUP_PLANNER_CORE_MESH_PART_GENERATORS_H_
