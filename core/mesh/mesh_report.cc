#include "core/mesh/mesh_report.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "core/common/parallel_for.h"
#include "core/common/status_macros.h"
#include "core/mesh/edge_uses.h"
#include "tbb/parallel_sort.h"

namespace sp {
namespace {

constexpr size_t kUseGrain = 65536;
constexpr size_t kFaceGrain = 16384;

// The uses of the valid faces' edges, and group_of[3 f + k] = the first use of the k-th edge
// face f had when the table was built (-1 for invalid faces).
struct EdgeTable {
  std::vector<EdgeUse> uses;
  std::vector<int64_t> group_of;  // 3 #F
};

bool SameEdge(const EdgeUse& u, int32_t a, int32_t b) { return u.lo == std::min(a, b) && u.hi == std::max(a, b); }

EdgeTable BuildEdgeTable(const TriangleMesh& mesh, const std::vector<bool>& valid) {
  EdgeTable table;
  table.uses = SortedEdgeUses(mesh, valid);
  table.group_of.assign(mesh.faces.size() * 3, -1);
  // A chunk finds the first use of its first use's edge by walking back, then follows the groups
  // forward (linear however many faces share an edge). Faces with a repeated vertex are
  // degenerate and not in the table, so every slot has one writer.
  const std::vector<EdgeUse>& uses = table.uses;
  auto same_edge = [&](size_t i, size_t j) { return uses[i].lo == uses[j].lo && uses[i].hi == uses[j].hi; };
  const absl::Status done =
      ParallelForChunks(uses.size(), kUseGrain, StopToken{}, [&](size_t chunk_begin, size_t chunk_end) {
        size_t begin = chunk_begin;
        while (begin > 0 && same_edge(begin - 1, chunk_begin)) --begin;
        for (size_t i = chunk_begin; i < chunk_end; ++i) {
          if (i > chunk_begin && !same_edge(i - 1, i)) begin = i;
          const Face& t = mesh.faces[uses[i].face];
          for (int k = 0; k < 3; ++k) {
            if (SameEdge(uses[i], t[k], t[(k + 1) % 3])) {
              table.group_of[3 * static_cast<size_t>(uses[i].face) + k] = static_cast<int64_t>(begin);
            }
          }
        }
      });
  SP_CHECK(done.ok());  // a token nobody can stop
  return table;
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
  return *AnalyzeAndOrient(mesh, options, StopToken());  // a token nobody stops
}

absl::StatusOr<MeshReport> AnalyzeAndOrient(TriangleMesh& mesh, const OrientOptions& options, const StopToken& stop) {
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

  // Degenerate and duplicate faces: among faces with the same vertex set, the first is kept.
  // Each face's area, test and vertex set in parallel ranges; the area is summed in face order.
  std::vector<std::pair<Face, int32_t>> sorted_faces(mesh.faces.size());
  std::vector<double> areas(mesh.faces.size());
  SP_RETURN_IF_ERROR(ParallelForChunks(mesh.faces.size(), kFaceGrain, stop, [&](size_t begin, size_t end) {
    for (size_t f = begin; f < end; ++f) {
      const Face& t = mesh.faces[f];
      const double area = FaceArea(mesh, static_cast<int32_t>(f));
      const bool degenerate = t[0] == t[1] || t[1] == t[2] || t[0] == t[2] || !(area > min_area);
      areas[f] = degenerate ? -1.0 : area;  // areas are >= 0: -1 marks a degenerate face
      Face key = t;
      std::sort(key.begin(), key.end());
      sorted_faces[f] = {key, static_cast<int32_t>(f)};
    }
  }));
  for (int32_t f = 0; f < r.face_count; ++f) {
    if (areas[f] < 0.0) {
      r.degenerate_faces.push_back(f);
    } else {
      r.surface_area += areas[f];
    }
  }
  sorted_faces.erase(std::remove_if(sorted_faces.begin(), sorted_faces.end(),
                                    [&](const std::pair<Face, int32_t>& e) { return areas[e.second] < 0.0; }),
                     sorted_faces.end());
  std::vector<double>().swap(areas);
  // (vertex set, face) pairs are distinct, so any sort gives this one order; compared member by
  // member (std::array's operator< goes through a generic lexicographic compare).
  tbb::parallel_sort(sorted_faces.begin(), sorted_faces.end(),
                     [](const std::pair<Face, int32_t>& a, const std::pair<Face, int32_t>& b) {
                       const Face &x = a.first, &y = b.first;
                       if (x[0] != y[0]) return x[0] < y[0];
                       if (x[1] != y[1]) return x[1] < y[1];
                       if (x[2] != y[2]) return x[2] < y[2];
                       return a.second < b.second;
                     });
  SP_RETURN_IF_ERROR(stop.Check());
  for (size_t i = 1; i < sorted_faces.size(); ++i) {
    if (sorted_faces[i].first != sorted_faces[i - 1].first) continue;
    const int32_t f = sorted_faces[i].second;
    r.duplicate_faces.push_back(f);
    r.surface_area -= FaceArea(mesh, f);
  }
  std::sort(r.duplicate_faces.begin(), r.duplicate_faces.end());
  const std::vector<bool> valid = ValidFaceMask(r);

  const EdgeTable edges = BuildEdgeTable(mesh, valid);
  SP_RETURN_IF_ERROR(stop.Check());
  for (size_t begin = 0, end = 0; begin < edges.uses.size(); begin = end) {
    end = EdgeGroupEnd(edges.uses, begin);
    const size_t count = end - begin;
    if (count == 1) ++r.boundary_edges;
    if (count > 2) ++r.non_manifold_edges;
    if (count == 2 && edges.uses[begin].forward == edges.uses[begin + 1].forward) ++r.inconsistent_edges;
  }
  r.closed = r.face_count > 0 && r.boundary_edges == 0 && r.non_manifold_edges == 0 &&
             static_cast<int64_t>(r.degenerate_faces.size() + r.duplicate_faces.size()) < r.face_count;

  // Components (over every edge) and, with repair, consistent winding (over manifold edges).
  std::vector<int32_t> component(mesh.faces.size(), -1);
  uint32_t visited = 0;
  std::vector<int32_t> queue;
  for (int32_t seed = 0; seed < r.face_count; ++seed) {
    if (!valid[seed] || component[seed] >= 0) continue;
    const int32_t id = static_cast<int32_t>(r.connected_components++);
    // First in, first out: queue[head] is the front.
    queue.assign(1, seed);
    component[seed] = id;
    for (size_t head = 0; head < queue.size(); ++head) {
      const int32_t f = queue[head];
      if ((++visited & 0xFFFF) == 0) SP_RETURN_IF_ERROR(stop.Check());
      const Face t = mesh.faces[f];
      for (int k = 0; k < 3; ++k) {
        const int32_t a = t[k], b = t[(k + 1) % 3];
        // By key, not by k: the repair may have reversed f since the table was built.
        int64_t group = -1;
        for (int j = 0; j < 3; ++j) {
          const int64_t g = edges.group_of[3 * static_cast<size_t>(f) + j];
          if (g >= 0 && SameEdge(edges.uses[g], a, b)) group = g;
        }
        if (group < 0) continue;
        const size_t group_end = EdgeGroupEnd(edges.uses, static_cast<size_t>(group));
        for (size_t i = static_cast<size_t>(group); i < group_end; ++i) {
          const EdgeUse& u = edges.uses[i];
          if (u.face == f || component[u.face] >= 0) continue;
          component[u.face] = id;
          if (options.repair && group_end - static_cast<size_t>(group) == 2) {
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
