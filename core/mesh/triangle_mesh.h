// The indexed triangle mesh every stage works on (Mesh stage of docs/ARCHITECTURE.md).
// Face i is always the i-th triangle of the input file in reading order (polygons fan-triangulated
// in order), so per-face outputs can be mapped back to the user's file.
#ifndef SETUP_PLANNER_CORE_MESH_TRIANGLE_MESH_H_
#define SETUP_PLANNER_CORE_MESH_TRIANGLE_MESH_H_

#include <array>
#include <cstdint>
#include <vector>

#include "core/common/vec3.h"

namespace sp {

using Face = std::array<int32_t, 3>;

struct TriangleMesh {
  std::vector<Vec3> vertices;  // #V positions
  std::vector<Face> faces;     // #F triangles, indices into `vertices`, counter-clockwise = outward
};

// Unnormalized normal (b - a) x (c - a); its length is twice the area.
inline Vec3 FaceNormalScaled(const TriangleMesh& mesh, int32_t f) {
  const Face& t = mesh.faces[f];
  const Vec3& a = mesh.vertices[t[0]];
  return Cross(mesh.vertices[t[1]] - a, mesh.vertices[t[2]] - a);
}
inline double FaceArea(const TriangleMesh& mesh, int32_t f) { return 0.5 * Norm(FaceNormalScaled(mesh, f)); }
// Unit outward normal; zero for a degenerate face.
inline Vec3 FaceNormal(const TriangleMesh& mesh, int32_t f) { return Normalized(FaceNormalScaled(mesh, f)); }
inline Vec3 FaceCentroid(const TriangleMesh& mesh, int32_t f) {
  const Face& t = mesh.faces[f];
  return (mesh.vertices[t[0]] + mesh.vertices[t[1]] + mesh.vertices[t[2]]) / 3.0;
}

}  // namespace sp

#endif  // SETUP_PLANNER_CORE_MESH_TRIANGLE_MESH_H_
