#include "core/visibility/inflated_pieces.h"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <limits>

#include "core/common/angles.h"
#include "core/common/parallel_for.h"
#include "core/common/status_macros.h"
#include "core/mesh/vertex_faces.h"

namespace sp::visibility_internal {
namespace {

// Unit vector in the plane of a face, perpendicular to the edge direction k (unit), pointing
// from the edge into the face (towards its third vertex c). Zero if the face is degenerate.
Vec3 InFaceDirection(const Vec3& a, const Vec3& k, const Vec3& c) {
  const Vec3 ac = c - a;
  return Normalized(ac - k * Dot(ac, k));
}

Vec3 PerpendicularPart(const Vec3& v, const Vec3& k) { return Normalized(v - k * Dot(v, k)); }

// Roots of A t^2 + 2 B t + C = 0 in increasing order; false if none (or A == 0). The stable
// form avoids cancellation when one root is near zero (rays start next to the surface).
bool Roots(double A, double B, double C, double* t0, double* t1) {
  if (!(A > 0.0)) return false;
  const double disc = B * B - A * C;
  if (!(disc >= 0.0)) return false;
  const double q = -(B + std::copysign(std::sqrt(disc), B));
  if (q == 0.0) {
    *t0 = *t1 = 0.0;  // B = 0 and disc = 0: tangent at t = 0
    return true;
  }
  *t0 = q / A;
  *t1 = C / q;
  if (*t0 > *t1) std::swap(*t0, *t1);
  return true;
}

// Per-axis range of the arc u(phi) = cos(phi) m + sin(phi) w, |phi| <= alpha (m, w orthonormal,
// alpha in [0, pi] given by ca = cos(alpha), sa = sin(alpha)).
void ArcRange(const Vec3& m, const Vec3& w, double ca, double sa, Vec3* lo, Vec3* hi) {
  for (int i = 0; i < 3; ++i) {
    const double e0 = m[i] * ca - w[i] * sa, e1 = m[i] * ca + w[i] * sa;
    const double radius = std::sqrt(m[i] * m[i] + w[i] * w[i]);
    // m_i cos(phi) + w_i sin(phi) = radius cos(phi - phi_i) peaks at phi_i and is least half a
    // turn away; inside the arc (|phi_i| <= alpha, i.e. m_i >= radius cos(alpha), and likewise
    // -m_i for the least) they are the extremes, else the arc's ends are. Where the test is
    // decided by round-off the two candidates agree to round-off, far below the boxes' pad.
    (*hi)[i] = m[i] >= radius * ca ? radius : std::max(e0, e1);
    (*lo)[i] = -m[i] >= radius * ca ? -radius : std::min(e0, e1);
  }
}

// Work units of the parallel loops: large enough to amortise the scheduling, small enough that
// the stop token is polled every few milliseconds.
constexpr size_t kUsesPerRange = 65536;
constexpr size_t kVerticesPerRange = 8192;
constexpr size_t kFacesPerRange = 32768;

// The pieces of a range of edges or vertices, concatenated in range order afterwards so that the
// result does not depend on how the ranges were scheduled.
struct EdgePieces {
  std::vector<std::pair<int32_t, int32_t>> capsules;
  std::vector<Strip> strips;
  int64_t culled = 0;
};
struct RangeGroups {
  std::vector<PieceGroup> groups;
};
struct VertexPieces {
  std::vector<Patch> patches;
  std::vector<int32_t> spheres;
  int64_t culled = 0;
};

// The pieces of the edge whose uses are uses[i, j) (docs/ACCESSIBILITY.md, "Culled inflated
// scene"): a capsule, one or two strips, or nothing.
void AddEdgePieces(const TriangleMesh& mesh, const std::vector<Vec3>& face_normals, const std::vector<EdgeUse>& uses,
                   size_t i, size_t j, bool two_sided, bool full_capsules, double margin, EdgePieces* out) {
  const int32_t lo = uses[i].lo, hi = uses[i].hi;
  auto capsule = [&] { out->capsules.emplace_back(lo, hi); };
  const Vec3 &a = mesh.vertices[lo], &b = mesh.vertices[hi];
  const Vec3 k = Normalized(b - a);
  if (full_capsules || j - i != 2 || SquaredNorm(k) == 0.0) {
    capsule();
    return;
  }
  const int32_t f1 = uses[i].face, f2 = uses[i + 1].face;
  Vec3 n1 = face_normals[f1], n2 = face_normals[f2];
  auto third = [&](int32_t f) {
    const Face& t = mesh.faces[f];
    for (int c = 0; c < 3; ++c) {
      if (t[c] != lo && t[c] != hi) return mesh.vertices[t[c]];
    }
    return a;  // repeated index: the face is degenerate and rejected below
  };
  const Vec3 t1 = InFaceDirection(a, k, third(f1)), t2 = InFaceDirection(a, k, third(f2));
  // Faces traversing the edge the same way (possible only in two-sided scenes) describe the
  // same two half-planes; flip one normal so n1 + n2 bisects a side.
  if (uses[i].forward == uses[i + 1].forward) n2 = -n2;
  const Vec3 bisector = PerpendicularPart(n1 + n2, k);
  if (SquaredNorm(n1) == 0.0 || SquaredNorm(n2) == 0.0 || SquaredNorm(t1) == 0.0 || SquaredNorm(t2) == 0.0 ||
      SquaredNorm(n1 + n2) < 1e-12 || SquaredNorm(bisector) == 0.0) {
    capsule();
    return;
  }
  // The normal wedge {u perpendicular to k : u . t1 <= 0, u . t2 <= 0} spans n1 .. n2 on
  // the side -(t1 + t2) points to; theta is its angle.
  const double theta = AngleBetween(n1, n2);
  const bool convex = Dot(-(t1 + t2), n1 + n2) > 0.0;
  const double half = 0.5 * theta + margin;
  if (2.0 * half > kMaxStripWedgeRad) {
    capsule();
    return;
  }
  const Vec3 wedge_side = convex ? bisector : -bisector;
  bool any = false;
  // One-sided, the side -(n1 + n2) is inside the part: its points are never the first
  // boundary point of a ray from outside.
  if (two_sided || convex) {
    out->strips.push_back({lo, hi, wedge_side, std::cos(half), a, b - a});
    any = true;
  }
  // The other side has no normal wedge; its offset faces cross each other, each
  // reaching about radius * theta / 2 past the crossing. When that is less than the
  // overlap radius * margin the strips give elsewhere, a thin strip covers the crossing.
  if ((two_sided || !convex) && theta <= 2.0 * margin) {
    out->strips.push_back({lo, hi, -wedge_side, std::cos(half), a, b - a});
    any = true;
  }
  if (!any) ++out->culled;
}

// Scratch buffers of AddVertexPieces, reused across the vertices of a range.
struct VertexScratch {
  std::vector<Vec3> rays;
  std::vector<double> angles;
};

// Cone of a vertex: the unit vectors u with u . e_j <= 0 for every incident edge direction e_j
// (the directions from v in which v is the closest point of the surface). Adds the pieces that
// cover it to `out`.
void AddVertexPieces(int32_t v, const Vec3& centre, const std::vector<Vec3>& edges, const Vec3& face_normal_sum,
                     bool two_sided, double margin, VertexScratch* scratch, VertexPieces* out) {
  if (static_cast<int>(edges.size()) > kMaxPatchValence) {
    out->spheres.push_back(v);
    return;
  }
  // Extreme rays of a pointed polyhedral cone lie on two of its facet planes u . e_i = 0,
  // u . e_j = 0: the cross products of pairs of edges that satisfy every constraint. The slack
  // only absorbs round-off, which grows as the pair gets closer to parallel (true extreme rays
  // satisfy the constraints exactly; accepting a few more rays only widens the cap). Both
  // signs of a pair's ray are tested with one set of dot products: with s' = -s, the rounded
  // s' . e is exactly -(s . e).
  std::vector<Vec3>& rays = scratch->rays;
  rays.clear();
  for (size_t i = 0; i < edges.size(); ++i) {
    for (size_t j = i + 1; j < edges.size(); ++j) {
      const Vec3 w = Cross(edges[i], edges[j]);
      const double len = Norm(w);
      if (!(len > 1e-12)) continue;
      const double slack = 1e-9 + 1e-14 / len;
      const Vec3 s = w / len;
      bool plus = true, minus = true;
      for (const Vec3& e : edges) {
        const double h = Dot(s, e);
        plus = plus && !(h > slack);
        minus = minus && !(-h > slack);
        if (!plus && !minus) break;
      }
      if (plus) rays.push_back(s);
      if (minus) rays.push_back(-s);
    }
  }
  const Vec3 n = Normalized(face_normal_sum);
  auto add_patch = [&](const Vec3& axis, double half_angle) {
    out->patches.push_back({v, axis, std::cos(half_angle), centre});
  };
  if (rays.empty()) {
    // Empty cone (a saddle or a concave corner): no point of the boundary has v as its closest
    // point, so no piece is needed. Nearly flat vertices still get a cap of the margin's size
    // around the normal: the offset faces around them meet at float precision.
    double tilt = 0.0;
    for (const Vec3& e : edges) tilt = std::max(tilt, std::fabs(Dot(e, n)));
    if (SquaredNorm(n) > 0.0 && tilt <= std::sin(margin)) {
      add_patch(n, margin);
      if (two_sided) add_patch(-n, margin);
    } else {
      ++out->culled;
    }
    return;
  }
  Vec3 sum;
  for (const Vec3& s : rays) sum += s;
  if (Norm(sum) > 1e-3 * static_cast<double>(rays.size())) {
    const Vec3 axis = Normalized(sum);
    double spread = 0.0;
    for (const Vec3& s : rays) spread = std::max(spread, AngleBetween(axis, s));
    // A spherical cap narrower than a hemisphere is convex, so holding the extreme rays it holds
    // the whole cone.
    if (spread + margin <= kMaxPatchCapRad) {
      add_patch(axis, spread + margin);
      return;
    }
  }
  // Both s and -s in the cone: every edge is perpendicular to s (a flat vertex). The cone is the
  // line through s only if the edges surround the vertex in that plane (no angular gap of pi or
  // more); otherwise it also holds in-plane directions that no pair of edges yields, and the
  // vertex gets a sphere. One-sided, only the outward side of the line is outside the part.
  const Vec3 s0 = rays[0];
  bool line = true;
  for (const Vec3& s : rays) line = line && std::fabs(Dot(s, s0)) >= 1.0 - 1e-9;
  if (line) {
    const Vec3 x_axis = AnyOrthogonal(s0), y_axis = Cross(s0, x_axis);
    std::vector<double>& angles = scratch->angles;
    angles.clear();
    for (const Vec3& e : edges) angles.push_back(std::atan2(Dot(e, y_axis), Dot(e, x_axis)));
    std::sort(angles.begin(), angles.end());
    double gap = angles.front() + 2.0 * kPi - angles.back();
    for (size_t i = 1; i < angles.size(); ++i) gap = std::max(gap, angles[i] - angles[i - 1]);
    line = gap < kPi - 1e-6;
  }
  if (line) {
    if (two_sided) {
      add_patch(s0, margin);
      add_patch(-s0, margin);
      return;
    }
    const double side = Dot(s0, n);
    if (std::fabs(side) >= 0.5) {
      add_patch(side > 0 ? s0 : -s0, margin);
      return;
    }
  }
  out->spheres.push_back(v);
}

// Concatenates parts[r].*member for r in order into `out` (resized, not value-initialised):
// each part is copied to its offset and freed in parallel ranges, so that the copies, the first
// touch of `out` and the frees all run on every core.
template <typename Part, typename T>
absl::Status Concatenate(std::vector<Part>& parts, std::vector<T> Part::*member, PieceArray<T>* out,
                         const StopToken& stop) {
  std::vector<size_t> offsets(parts.size() + 1, 0);
  for (size_t r = 0; r < parts.size(); ++r) offsets[r + 1] = offsets[r] + (parts[r].*member).size();
  out->resize(offsets.back());
  return ParallelForChunks(parts.size(), 1, stop, [&](size_t begin, size_t end) {
    for (size_t r = begin; r < end; ++r) {
      std::vector<T>& part = parts[r].*member;
      std::copy(part.begin(), part.end(), out->begin() + static_cast<std::ptrdiff_t>(offsets[r]));
      std::vector<T>().swap(part);
    }
  });
}

// Float bounds that hold [lo, hi] (rounded outwards, plus a relative pad): Embree must never cull
// a piece whose double-precision test would hit. Monotone in each coordinate, so the padded union
// of boxes holds every padded box.
void PadToFloat(const Vec3& lo, const Vec3& hi, double radius, float* lo_out, float* hi_out) {
  for (int i = 0; i < 3; ++i) {
    lo_out[i] = std::nextafter(static_cast<float>(lo[i] - 1e-7 * (std::fabs(lo[i]) + radius)),
                               -std::numeric_limits<float>::infinity());
    hi_out[i] = std::nextafter(static_cast<float>(hi[i] + 1e-7 * (std::fabs(hi[i]) + radius)),
                               std::numeric_limits<float>::infinity());
  }
}

// Fills pieces->groups: per vertex v, in vertex order, its patches and the strips whose edge
// starts at v (strips are sorted by their lower vertex, patches by their vertex), chunked into
// groups of at most kMaxGroupPieces. Ranges of vertices run in parallel and are concatenated in
// order, so the groups do not depend on scheduling.
absl::Status GroupPieces(size_t vertex_count, const StopToken& stop, InflatedPieces* pieces) {
  const PieceArray<Strip>& strips = pieces->strips;
  const PieceArray<Patch>& patches = pieces->patches;
  const size_t ranges = std::max<size_t>(1, (vertex_count + kVerticesPerRange - 1) / kVerticesPerRange);
  std::vector<RangeGroups> range_groups(ranges);
  SP_RETURN_IF_ERROR(ParallelForChunks(ranges, 1, stop, [&](size_t first_range, size_t last_range) {
    for (size_t r = first_range; r < last_range; ++r) {
      const int32_t v_begin = static_cast<int32_t>(r * kVerticesPerRange);
      const int32_t v_end = static_cast<int32_t>(std::min(vertex_count, (r + 1) * kVerticesPerRange));
      size_t s =
          std::lower_bound(strips.begin(), strips.end(), v_begin, [](const Strip& x, int32_t v) { return x.a < v; }) -
          strips.begin();
      size_t p =
          std::lower_bound(patches.begin(), patches.end(), v_begin, [](const Patch& x, int32_t v) { return x.v < v; }) -
          patches.begin();
      std::vector<PieceGroup>& out = range_groups[r].groups;
      while (true) {
        // The next vertex with a piece, and its pieces.
        const int32_t sv = s < strips.size() ? strips[s].a : v_end;
        const int32_t pv = p < patches.size() ? patches[p].v : v_end;
        const int32_t v = std::min(sv, pv);
        if (v >= v_end) break;
        size_t s_end = s, p_end = p;
        while (s_end < strips.size() && strips[s_end].a == v) ++s_end;
        while (p_end < patches.size() && patches[p_end].v == v) ++p_end;
        while (s < s_end || p < p_end) {
          PieceGroup group;
          group.patch_begin = static_cast<int32_t>(p);
          p = std::min(p_end, p + kMaxGroupPieces);
          group.patch_end = static_cast<int32_t>(p);
          group.strip_begin = static_cast<int32_t>(s);
          s = std::min(s_end, s + (kMaxGroupPieces - (group.patch_end - group.patch_begin)));
          group.strip_end = static_cast<int32_t>(s);
          Vec3 lo, hi, piece_lo, piece_hi;
          bool first = true;
          auto add = [&] {
            for (int i = 0; i < 3; ++i) {
              lo[i] = first ? piece_lo[i] : std::min(lo[i], piece_lo[i]);
              hi[i] = first ? piece_hi[i] : std::max(hi[i], piece_hi[i]);
            }
            first = false;
          };
          for (int32_t i = group.patch_begin; i < group.patch_end; ++i) {
            PatchBounds(*pieces, patches[i], &piece_lo, &piece_hi);
            add();
          }
          for (int32_t i = group.strip_begin; i < group.strip_end; ++i) {
            StripBounds(*pieces, strips[i], &piece_lo, &piece_hi);
            add();
          }
          PadToFloat(lo, hi, pieces->radius, group.lo, group.hi);
          out.push_back(group);
        }
      }
    }
  }));
  return Concatenate(range_groups, &RangeGroups::groups, &pieces->groups, stop);
}

}  // namespace

absl::StatusOr<InflatedPieces> BuildInflatedPieces(const TriangleMesh& mesh, const std::vector<EdgeUse>& uses,
                                                   double radius, double extent, bool two_sided, bool full_capsules,
                                                   const StopToken& stop) {
  SP_CHECK(radius > 0.0);
  InflatedPieces out;
  out.radius = radius;
  // Float round-off of the offset faces' vertices is about FLT_EPSILON * E; the margin makes
  // neighbouring pieces overlap by radius * margin, 16 times that (and at least 1e-3 rad).
  // With no margin the seam test (culled_scene_test.cc) finds leaking rays.
  out.margin_rad = std::clamp(16.0 * FLT_EPSILON * extent / radius, 1e-3, 0.25);
  const double margin = out.margin_rad;

  // Edges, in ranges of whole edge groups processed in parallel.
  const size_t range_count = std::max<size_t>(1, uses.size() / kUsesPerRange);
  std::vector<size_t> bounds(range_count + 1, uses.size());
  bounds[0] = 0;
  for (size_t r = 1; r < range_count; ++r) {
    size_t b = std::max(bounds[r - 1], uses.size() * r / range_count);
    while (b > 0 && b < uses.size() && uses[b].lo == uses[b - 1].lo && uses[b].hi == uses[b - 1].hi) ++b;
    bounds[r] = b;
  }
  // FaceNormal of every face, computed once instead of once per edge of the face.
  std::vector<Vec3> face_normals(full_capsules ? 0 : mesh.faces.size());
  SP_RETURN_IF_ERROR(ParallelForChunks(face_normals.size(), kFacesPerRange, stop, [&](size_t begin, size_t end) {
    for (size_t f = begin; f < end; ++f) face_normals[f] = FaceNormal(mesh, static_cast<int32_t>(f));
  }));
  std::vector<EdgePieces> edge_pieces(range_count);
  SP_RETURN_IF_ERROR(ParallelForChunks(range_count, 1, stop, [&](size_t first_range, size_t last_range) {
    for (size_t r = first_range; r < last_range; ++r) {
      EdgePieces& piece = edge_pieces[r];
      // An edge has strips only with exactly two uses, and then one strip (one-sided: the convex
      // and the concave case exclude each other) or two: reserved up front, not grown.
      if (!full_capsules) piece.strips.reserve((bounds[r + 1] - bounds[r]) / (two_sided ? 1 : 2));
      for (size_t i = bounds[r]; i < bounds[r + 1];) {
        const size_t j = EdgeGroupEnd(uses, i);
        AddEdgePieces(mesh, face_normals, uses, i, j, two_sided, full_capsules, margin, &piece);
        i = j;
      }
    }
  }));
  std::vector<Vec3>().swap(face_normals);
  // Concatenated in range order into arrays of the exact size, each range freed once copied:
  // the pieces are held about once, not twice. The capsules are few.
  size_t capsule_total = 0;
  for (const EdgePieces& piece : edge_pieces) capsule_total += piece.capsules.size();
  out.capsules.reserve(capsule_total);
  std::vector<char> has_capsule(mesh.vertices.size(), 0);
  for (EdgePieces& piece : edge_pieces) {
    out.capsules.insert(out.capsules.end(), piece.capsules.begin(), piece.capsules.end());
    out.culled_edges += piece.culled;
    for (const auto& [lo, hi] : piece.capsules) has_capsule[lo] = has_capsule[hi] = 1;
    std::vector<std::pair<int32_t, int32_t>>().swap(piece.capsules);
  }
  SP_RETURN_IF_ERROR(Concatenate(edge_pieces, &EdgePieces::strips, &out.strips, stop));
  std::vector<EdgePieces>().swap(edge_pieces);
  SP_RETURN_IF_ERROR(stop.Check());

  // Vertices: a native capsule's spherical end already is the whole ball.
  SP_ASSIGN_OR_RETURN(const VertexFaces corners, BuildVertexFaces(mesh, stop));
  const size_t vertex_count = mesh.vertices.size();
  const size_t vertex_ranges = std::max<size_t>(1, (vertex_count + kVerticesPerRange - 1) / kVerticesPerRange);
  std::vector<VertexPieces> vertex_pieces(vertex_ranges);
  SP_RETURN_IF_ERROR(ParallelForChunks(vertex_ranges, 1, stop, [&](size_t first_range, size_t last_range) {
    std::vector<int32_t> neighbours;
    std::vector<Vec3> directions;
    VertexScratch scratch;
    for (size_t r = first_range; r < last_range; ++r) {
      VertexPieces& piece = vertex_pieces[r];
      const size_t end = std::min(vertex_count, (r + 1) * kVerticesPerRange);
      // At most one patch per vertex, two when two-sided (none with full capsules).
      if (!full_capsules) piece.patches.reserve((end - r * kVerticesPerRange) * (two_sided ? 2 : 1));
      for (size_t v = r * kVerticesPerRange; v < end; ++v) {
        const int64_t first = corners.offsets[v], last = corners.offsets[v + 1];
        if (first == last || has_capsule[v]) continue;  // unreferenced, or a capsule's end covers it
        // The vertex's neighbours in increasing order, and its faces' scaled normals summed in
        // face order (once per corner).
        neighbours.clear();
        Vec3 normal_sum;
        for (int64_t c = first; c < last; ++c) {
          const int32_t f = corners.faces[c];
          normal_sum += FaceNormalScaled(mesh, f);
          for (int k = 0; k < 3; ++k) {
            if (mesh.faces[f][k] != static_cast<int32_t>(v)) neighbours.push_back(mesh.faces[f][k]);
          }
        }
        if (neighbours.empty()) {  // a point-like face (all three indices equal)
          piece.spheres.push_back(static_cast<int32_t>(v));
          continue;
        }
        std::sort(neighbours.begin(), neighbours.end());
        neighbours.erase(std::unique(neighbours.begin(), neighbours.end()), neighbours.end());
        directions.clear();
        for (int32_t u : neighbours) directions.push_back(Normalized(mesh.vertices[u] - mesh.vertices[v]));
        AddVertexPieces(static_cast<int32_t>(v), mesh.vertices[v], directions, normal_sum, two_sided, margin, &scratch,
                        &piece);
      }
    }
  }));
  size_t sphere_total = 0;
  for (const VertexPieces& piece : vertex_pieces) sphere_total += piece.spheres.size();
  out.spheres.reserve(sphere_total);
  for (VertexPieces& piece : vertex_pieces) {
    out.spheres.insert(out.spheres.end(), piece.spheres.begin(), piece.spheres.end());
    out.culled_vertices += piece.culled;
    std::vector<int32_t>().swap(piece.spheres);
  }
  SP_RETURN_IF_ERROR(Concatenate(vertex_pieces, &VertexPieces::patches, &out.patches, stop));
  std::vector<VertexPieces>().swap(vertex_pieces);
  SP_RETURN_IF_ERROR(GroupPieces(vertex_count, stop, &out));
  return out;
}

InflatedPieces BuildInflatedPieces(const TriangleMesh& mesh, double radius, double extent, bool two_sided,
                                   bool full_capsules) {
  absl::StatusOr<InflatedPieces> pieces =
      BuildInflatedPieces(mesh, SortedEdgeUses(mesh), radius, extent, two_sided, full_capsules, StopToken{});
  SP_CHECK(pieces.ok());  // a token nobody can stop
  return *std::move(pieces);
}

bool IntersectStrip(const InflatedPieces& pieces, const Strip& strip, const Vec3& o, const Vec3& d, double t_near,
                    double t_far, double* t_hit, Vec3* normal) {
  const Vec3& a = strip.origin;
  const Vec3& k = strip.edge;
  const double len2 = SquaredNorm(k);
  const Vec3 p = o - a;
  const double pk = Dot(p, k) / len2, dk = Dot(d, k) / len2;
  const Vec3 p_perp = p - k * pk, d_perp = d - k * dk;
  const double rho = pieces.radius;
  const double B = Dot(p_perp, d_perp), C = SquaredNorm(p_perp) - rho * rho;
  // Outside the cylinder and moving away from its axis: both roots are negative.
  if (C > 0.0 && B >= 0.0 && t_near >= 0.0) return false;
  double roots[2];
  if (!Roots(SquaredNorm(d_perp), B, C, &roots[0], &roots[1])) return false;
  for (double t : roots) {
    if (!(t >= t_near && t <= t_far)) continue;
    const double s = pk + t * dk;
    if (!(s >= 0.0 && s <= 1.0)) continue;
    const Vec3 radial = p_perp + d_perp * t;
    if (Dot(radial, strip.axis) < strip.cos_limit * Norm(radial)) continue;
    *t_hit = t;
    if (normal != nullptr) *normal = radial;
    return true;
  }
  return false;
}

bool IntersectPatch(const InflatedPieces& pieces, const Patch& patch, const Vec3& o, const Vec3& d, double t_near,
                    double t_far, double* t_hit, Vec3* normal) {
  const Vec3 p = o - patch.centre;
  const double rho = pieces.radius;
  const double B = Dot(p, d), C = SquaredNorm(p) - rho * rho;
  if (C > 0.0 && B >= 0.0 && t_near >= 0.0) return false;  // outside and moving away
  double roots[2];
  if (!Roots(SquaredNorm(d), B, C, &roots[0], &roots[1])) return false;
  for (double t : roots) {
    if (!(t >= t_near && t <= t_far)) continue;
    const Vec3 radial = p + d * t;
    if (Dot(radial, patch.axis) < patch.cos_limit * Norm(radial)) continue;
    *t_hit = t;
    if (normal != nullptr) *normal = radial;
    return true;
  }
  return false;
}

void StripBounds(const InflatedPieces& pieces, const Strip& strip, Vec3* lo, Vec3* hi) {
  const Vec3& a = strip.origin;
  const Vec3 b = strip.origin + strip.edge;
  const Vec3 k = Normalized(strip.edge);
  const Vec3 w = Cross(k, strip.axis);
  // The strip's test is cos(phi) >= cos_limit: the arc |phi| <= acos(cos_limit).
  const double ca = std::clamp(strip.cos_limit, -1.0, 1.0);
  Vec3 arc_lo, arc_hi;
  ArcRange(strip.axis, w, ca, std::sqrt(std::max(0.0, 1.0 - ca * ca)), &arc_lo, &arc_hi);
  for (int i = 0; i < 3; ++i) {
    (*lo)[i] = std::min(a[i], b[i]) + pieces.radius * arc_lo[i];
    (*hi)[i] = std::max(a[i], b[i]) + pieces.radius * arc_hi[i];
  }
}

void PatchBounds(const InflatedPieces& pieces, const Patch& patch, Vec3* lo, Vec3* hi) {
  const Vec3& v = patch.centre;
  const double cos_beta = std::clamp(patch.cos_limit, -1.0, 1.0);
  const double sin_beta = std::sqrt(std::max(0.0, 1.0 - cos_beta * cos_beta));
  for (int i = 0; i < 3; ++i) {
    // With gamma the angle between the axis and +e_i (cos gamma = axis_i): within beta the cap
    // reaches +1 on axis i, else its highest point is at angle gamma - beta from +e_i, height
    // cos(gamma - beta); likewise for -e_i. As in ArcRange, a test decided by round-off picks
    // between two values that agree to round-off.
    const double a = std::clamp(patch.axis[i], -1.0, 1.0);
    const double across = std::sqrt(std::max(0.0, 1.0 - a * a));
    const double up = a >= cos_beta ? 1.0 : a * cos_beta + across * sin_beta;
    const double down = -a >= cos_beta ? -1.0 : a * cos_beta - across * sin_beta;
    (*lo)[i] = v[i] + pieces.radius * down;
    (*hi)[i] = v[i] + pieces.radius * up;
  }
}

}  // namespace sp::visibility_internal
