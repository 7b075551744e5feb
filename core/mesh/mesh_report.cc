#include "core/mesh/mesh_report.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <unordered_map>

namespace sp {
namespace {

uint64_t EdgeKey(int32_t a, int32_t b) {
  const uint32_t lo = static_cast<uint32_t>(std::min(a, b));
  const uint32_t hi = static_cast<uint32_t>(std::max(a, b));
  return (static_cast<uint64_t>(lo) << 32) | hi;
}

struct EdgeUse {
  int32_t face;
  bool forward;  // traversed lo -> hi
};

// Undirected edge -> the valid faces that use it, in face order.
std::unordered_map<uint64_t, std::vector<EdgeUse>> BuildEdgeMap(const TriangleMesh& mesh,
                                                                const std::vector<bool>& valid) {
  std::unordered_map<uint64_t, std::vector<EdgeUse>> edges;
  edges.reserve(mesh.faces.size() * 2);
  for (size_t f = 0; f < mesh.faces.size(); ++f) {
    if (!valid[f]) continue;
    const Face& t = mesh.faces[f];
    for (int k = 0; k < 3; ++k) {
      const int32_t a = t[k], b = t[(k + 1) % 3];
      edges[EdgeKey(a, b)].push_back({static_cast<int32_t>(f), a < b});
    }
  }
  return edges;
}

double SignedVolume(const TriangleMesh& mesh, const std::vector<bool>& valid) {
  double volume = 0.0;
  for (size_t f = 0; f < mesh.faces.size(); ++f) {
    if (!valid[f]) continue;
    const Face& t = mesh.faces[f];
    volume += Dot(mesh.vertices[t[0]], Cross(mesh.vertices[t[1]], mesh.vertices[t[2]]));
  }
  return volume / 6.0;
}

void Reverse(Face& t) { std::swap(t[1], t[2]); }

}  // namespace

std::vector<bool> ValidFaceMask(const MeshReport& report) {
  std::vector<bool> valid(report.face_count, true);
  for (int32_t f : report.degenerate_faces) valid[f] = false;
  for (int32_t f : report.duplicate_faces) valid[f] = false;
  return valid;
}

MeshReport AnalyzeAndOrient(TriangleMesh& mesh, const OrientOptions& options) {
  MeshReport r;
  r.vertex_count = static_cast<int64_t>(mesh.vertices.size());
  r.face_count = static_cast<int64_t>(mesh.faces.size());
  if (!mesh.vertices.empty()) {
    r.bbox_min = r.bbox_max = mesh.vertices[0];
    for (const Vec3& v : mesh.vertices) {
      for (int c = 0; c < 3; ++c) {
        r.bbox_min[c] = std::min(r.bbox_min[c], v[c]);
        r.bbox_max[c] = std::max(r.bbox_max[c], v[c]);
      }
    }
  }
  r.bbox_diagonal = Norm(r.bbox_max - r.bbox_min);
  const double min_area = kDegenerateRelativeArea * r.bbox_diagonal * r.bbox_diagonal;

  // Degenerate and duplicate faces.
  std::unordered_map<uint64_t, std::vector<int32_t>> by_min_edge;
  for (int32_t f = 0; f < r.face_count; ++f) {
    const Face& t = mesh.faces[f];
    const double area = FaceArea(mesh, f);
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2] || !(area > min_area)) {
      r.degenerate_faces.push_back(f);
      continue;
    }
    r.surface_area += area;
    Face s = t;
    std::sort(s.begin(), s.end());
    auto& bucket = by_min_edge[EdgeKey(s[0], s[1])];
    bool duplicate = false;
    for (int32_t g : bucket) {
      Face u = mesh.faces[g];
      std::sort(u.begin(), u.end());
      if (u == s) duplicate = true;
    }
    if (duplicate) {
      r.duplicate_faces.push_back(f);
      r.surface_area -= area;
    } else {
      bucket.push_back(f);
    }
  }
  const std::vector<bool> valid = ValidFaceMask(r);

  auto edges = BuildEdgeMap(mesh, valid);
  for (const auto& [key, uses] : edges) {
    if (uses.size() == 1) ++r.boundary_edges;
    if (uses.size() > 2) ++r.non_manifold_edges;
    if (uses.size() == 2 && uses[0].forward == uses[1].forward) ++r.inconsistent_edges;
  }
  r.closed = r.face_count > 0 && r.boundary_edges == 0 && r.non_manifold_edges == 0 &&
             static_cast<int64_t>(r.degenerate_faces.size() + r.duplicate_faces.size()) < r.face_count;

  // Components (over every edge) and, with repair, consistent winding (over manifold edges).
  std::vector<int32_t> component(mesh.faces.size(), -1);
  for (int32_t seed = 0; seed < r.face_count; ++seed) {
    if (!valid[seed] || component[seed] >= 0) continue;
    const int32_t id = static_cast<int32_t>(r.connected_components++);
    std::deque<int32_t> queue{seed};
    component[seed] = id;
    while (!queue.empty()) {
      const int32_t f = queue.front();
      queue.pop_front();
      const Face t = mesh.faces[f];
      for (int k = 0; k < 3; ++k) {
        const int32_t a = t[k], b = t[(k + 1) % 3];
        const auto& uses = edges[EdgeKey(a, b)];
        for (const EdgeUse& u : uses) {
          if (u.face == f || component[u.face] >= 0) continue;
          component[u.face] = id;
          if (options.repair && uses.size() == 2) {
            // f traverses a -> b; a consistent neighbour traverses b -> a.
            const Face& n = mesh.faces[u.face];
            bool same_direction = false;
            for (int j = 0; j < 3; ++j) same_direction |= (n[j] == a && n[(j + 1) % 3] == b);
            if (same_direction) {
              Reverse(mesh.faces[u.face]);
              ++r.faces_reoriented;
            }
          }
          queue.push_back(u.face);
        }
      }
    }
  }
  r.signed_volume = SignedVolume(mesh, valid);
  if (options.repair && r.closed && r.signed_volume < 0.0) {
    for (int32_t f = 0; f < r.face_count; ++f) Reverse(mesh.faces[f]);
    r.signed_volume = -r.signed_volume;
    r.flipped_outward = true;
  }
  return r;
}

}  // namespace sp
