// 3MF input (and output for tests and examples) with lib3mf 1.8 (its v1 C interface). The only
// translation unit that includes lib3mf is threemf_io.cc.
//
// Reading: every build item's object, with the item's transform; components objects are resolved
// recursively (each component's transform applied); triangles are listed build item by build item,
// object by object, in file order, so face i of the mesh is the i-th triangle of that walk. Mesh
// objects of type "support" or "solidsupport" are skipped (they are not part of the workpiece).
// The model's unit (micron, mm, cm, inch, foot, m) is reported; coordinates stay in it.
#ifndef SETUP_PLANNER_CORE_CAD_THREEMF_IO_H_
#define SETUP_PLANNER_CORE_CAD_THREEMF_IO_H_

#include <array>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "core/cad/cad_part.h"
#include "core/mesh/mesh_reader.h"
#include "core/mesh/triangle_mesh.h"

namespace sp {

// Reads 3MF `bytes`. InvalidArgument naming `source_name` when lib3mf cannot read the package,
// when no build item places a mesh, when an index is out of range, a coordinate not finite,
// components nest deeper than 32 levels, or more than limits.max_elements triangles would result.
absl::StatusOr<CadTessellation> Read3mf(absl::string_view bytes, const std::string& source_name,
                                        const ReadLimits& limits = {});

// Row-major 3 x 4 affine map p -> A p + t: {a00, a01, a02, t0, a10, ..., t2}.
using Affine3 = std::array<double, 12>;
inline constexpr Affine3 kIdentityAffine = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0};

// What Write3mf puts in a package: mesh objects, components objects referring to earlier
// objects, and build items. Index k of `objects` is resource id k + 1.
struct ThreeMfObject {
  TriangleMesh mesh;                                // used when components is empty
  std::vector<std::pair<int, Affine3>> components;  // (index into objects, transform)
};
struct ThreeMfModel {
  std::string unit = "mm";  // "micron", "mm", "cm", "inch", "foot", "m"
  std::vector<ThreeMfObject> objects;
  std::vector<std::pair<int, Affine3>> build;  // (index into objects, transform)
};

// The package bytes. InvalidArgument for an unknown unit, a bad object index or a lib3mf failure.
absl::StatusOr<std::string> Write3mf(const ThreeMfModel& model);

}  // namespace sp

#endif  // SETUP_PLANNER_CORE_CAD_THREEMF_IO_H_
