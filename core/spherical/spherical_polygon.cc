#include "core/spherical/spherical_polygon.h"

#include <algorithm>
#include <cstddef>
#include <utility>

#include "core/common/status_macros.h"
#include "core/spherical/exact_predicates.h"

namespace sp {
namespace {

bool IsZero(const Vec3& v) { return v.x == 0.0 && v.y == 0.0 && v.z == 0.0; }

// Drops zero vectors and exact duplicates of direction (same half-space), keeping first copies.
std::vector<Vec3> Deduplicate(std::vector<Vec3> normals) {
  std::vector<Vec3> out;
  out.reserve(normals.size());
  for (const Vec3& h : normals) {
    SP_CHECK(IsFinite(h));
    if (IsZero(h)) continue;
    bool seen = false;
    for (const Vec3& o : out) {
      if (SameDirection(o, h)) {
        seen = true;
        break;
      }
    }
    if (!seen) out.push_back(h);
  }
  return out;
}

// A vertex direction h[p] x h[q] (sign folded into the order of p and q).
struct SymbolicVertex {
  int p;
  int q;
};

// All distinct vertex directions h_a x h_b (either sign) that satisfy every constraint. Exact.
std::vector<SymbolicVertex> EnumerateVertices(const std::vector<Vec3>& h) {
  std::vector<SymbolicVertex> vertices;
  const int k = static_cast<int>(h.size());
  for (int a = 0; a < k; ++a) {
    for (int b = a + 1; b < k; ++b) {
      if (AreParallel(h[a], h[b])) continue;
      bool all_nonneg = true;
      bool all_nonpos = true;
      for (int c = 0; c < k && (all_nonneg || all_nonpos); ++c) {
        const int s = OrientationSign(h[a], h[b], h[c]);
        if (s < 0) all_nonneg = false;
        if (s > 0) all_nonpos = false;
      }
      for (int sign = 0; sign < 2; ++sign) {
        if (sign == 0 ? !all_nonneg : !all_nonpos) continue;
        const SymbolicVertex v = sign == 0 ? SymbolicVertex{a, b} : SymbolicVertex{b, a};
        bool duplicate = false;
        for (const SymbolicVertex& w : vertices) {
          // Same line (w lies on both planes of v) and same direction.
          if (OrientationSign(h[v.p], h[v.q], h[w.p]) == 0 && OrientationSign(h[v.p], h[v.q], h[w.q]) == 0 &&
              CrossDotSign(h[v.p], h[v.q], h[w.p], h[w.q]) > 0) {
            duplicate = true;
            break;
          }
        }
        if (!duplicate) vertices.push_back(v);
      }
    }
  }
  return vertices;
}

// Does constraint c vanish at vertex v?
bool VanishesAt(const std::vector<Vec3>& h, const SymbolicVertex& v, const Vec3& c) {
  return OrientationSign(h[v.p], h[v.q], c) == 0;
}

}  // namespace

SphericalPolygon::SphericalPolygon() = default;

SphericalPolygon SphericalPolygon::Hemisphere(const Vec3& pole) { return FromHalfspaces({pole}); }

SphericalPolygon SphericalPolygon::FromHalfspaces(std::vector<Vec3> normals) {
  // Incremental clipping keeps each step O(k) once the region is a proper polygon.
  SphericalPolygon result;
  for (const Vec3& h : normals) {
    SP_CHECK(IsFinite(h));
    result = result.Clip(h);
  }
  return result;
}

SphericalPolygon SphericalPolygon::Analyze(std::vector<Vec3> normals) {
  SphericalPolygon out;
  std::vector<Vec3> h = Deduplicate(std::move(normals));
  const int k = static_cast<int>(h.size());
  if (k == 0) return out;  // whole sphere
  out.kind_ = Kind::kDegenerate;
  int j = -1;
  for (int i = 1; i < k && j < 0; ++i) {
    if (!AreParallel(h[0], h[i])) j = i;
  }
  if (j < 0) {
    // Rank 1: a hemisphere, or a great circle when the opposite half-space is also present.
    out.halfspaces_ = {h[0]};
    if (k > 1) out.halfspaces_.push_back(h[1]);  // deduplicated, so h[1] = -h[0] direction
    return out;
  }
  int third = -1;
  for (int i = 1; i < k && third < 0; ++i) {
    if (OrientationSign(h[0], h[j], h[i]) != 0) third = i;
  }
  if (third < 0) {
    // Rank 2: every normal lies in the plane P orthogonal to l = h0 x hj, so l and -l are always
    // in the region. Its section by P is a cone K; K's boundary rays are orthogonal to some h:
    // candidate s (l x h_a); the sign of h_c on it is s * ((h0 x hj) . (h_a x h_c)).
    std::vector<std::pair<int, int>> rays;  // (a, s)
    for (int a = 0; a < k; ++a) {
      for (int s = -1; s <= 1; s += 2) {
        bool ok = true;
        for (int c = 0; c < k && ok; ++c) {
          if (s * CrossDotSign(h[0], h[j], h[a], h[c]) < 0) ok = false;
        }
        if (!ok) continue;
        bool duplicate = false;
        for (const auto& r : rays) {
          // l x h_a and l x h_b point the same way iff h_b = h_a (deduplicated away) or
          // h_b = -h_a with opposite s.
          if (OppositeDirection(h[r.first], h[a]) && r.second == -s) duplicate = true;
        }
        if (!duplicate) rays.emplace_back(a, s);
      }
    }
    if (rays.size() >= 2) {
      // A lune: its two bounding half-spaces are the normals of the two boundary rays.
      out.halfspaces_ = {h[rays[0].first], h[rays[1].first]};
    } else if (rays.size() == 1) {
      // A semicircle through l and -l towards the ray r = s (l x h_a): the plane h_a . d = 0
      // (both signs) and one constraint strictly positive on r. Kept minimal so that later
      // clips of long chains of coplanar normals stay O(1) (every side face of a prism).
      const int a = rays[0].first, s = rays[0].second;
      out.halfspaces_ = {h[a], -h[a]};
      for (int c = 0; c < k; ++c) {
        if (s * CrossDotSign(h[0], h[j], h[a], h[c]) > 0) {
          out.halfspaces_.push_back(h[c]);
          break;
        }
      }
      SP_CHECK(out.halfspaces_.size() == 3);
    } else {
      // Two antipodal points l, -l: the two planes h_0 . d = 0 and h_j . d = 0.
      out.halfspaces_ = {h[0], -h[0], h[j], -h[j]};
    }
    return out;
  }
  // Rank 3: the region lies in an open hemisphere and is the cone over its vertices.
  const std::vector<SymbolicVertex> vertices = EnumerateVertices(h);
  if (vertices.empty()) {
    out.kind_ = Kind::kEmpty;
    out.halfspaces_ = std::move(h);
    return out;
  }
  if (vertices.size() == 1) {
    // A point v: the constraints vanishing at v span the plane orthogonal to v (else the region
    // would extend along it), so two independent ones g1, g2 with both signs pin the line of v
    // and one constraint strictly positive at v excludes -v. Five half-spaces however many
    // constraints met at v (the minimal form keeps later clips cheap).
    const SymbolicVertex& v = vertices[0];
    int g1 = -1, g2 = -1, positive = -1;
    for (int c = 0; c < k; ++c) {
      if (VanishesAt(h, v, h[c])) {
        if (g1 < 0) {
          g1 = c;
        } else if (g2 < 0 && !AreParallel(h[g1], h[c])) {
          g2 = c;
        }
      } else if (positive < 0) {
        positive = c;
      }
    }
    SP_CHECK(g1 >= 0 && g2 >= 0 && positive >= 0);
    out.halfspaces_ = {h[g1], -h[g1], h[g2], -h[g2], h[positive]};
    return out;
  }
  if (vertices.size() == 2) {
    // An arc v0 -> v1 (shorter than pi, the region lies in an open hemisphere) on the great
    // circle g . d = 0: some constraint vanishes at both ends (it is +-g: the region is flat, so
    // +-g generate the lineality of its dual cone, which only constraints parallel to g can do),
    // and each end has a constraint vanishing there and positive at the other end. The two
    // half-circles those cut from the great circle meet exactly in the arc.
    int g = -1, e0 = -1, e1 = -1;
    for (int c = 0; c < k; ++c) {
      const bool at0 = VanishesAt(h, vertices[0], h[c]);
      const bool at1 = VanishesAt(h, vertices[1], h[c]);
      if (at0 && at1) {
        if (g < 0) g = c;
      } else if (at0) {
        if (e0 < 0) e0 = c;
      } else if (at1) {
        if (e1 < 0) e1 = c;
      }
    }
    SP_CHECK(g >= 0 && e0 >= 0 && e1 >= 0);
    out.halfspaces_ = {h[g], -h[g], h[e0], h[e1]};
    return out;
  }
  // Proper polygon: facets are the constraints vanishing at two distinct vertices.
  std::vector<int> facets;
  for (int c = 0; c < k; ++c) {
    int count = 0;
    for (const SymbolicVertex& v : vertices) count += VanishesAt(h, v, h[c]) ? 1 : 0;
    if (count >= 2) facets.push_back(c);
  }
  SP_CHECK(facets.size() >= 3);
  // Counter-clockwise order: g follows f iff h_f x h_g is a vertex direction (not its antipode).
  const int f_count = static_cast<int>(facets.size());
  std::vector<int> next(f_count, -1);
  for (int f = 0; f < f_count; ++f) {
    for (int g = 0; g < f_count && next[f] < 0; ++g) {
      if (g == f) continue;
      const Vec3& hf = h[facets[f]];
      const Vec3& hg = h[facets[g]];
      if (AreParallel(hf, hg)) continue;
      for (const SymbolicVertex& v : vertices) {
        if (VanishesAt(h, v, hf) && VanishesAt(h, v, hg) && CrossDotSign(hf, hg, h[v.p], h[v.q]) > 0) {
          next[f] = g;
          break;
        }
      }
    }
    SP_CHECK(next[f] >= 0);
  }
  out.kind_ = Kind::kProper;
  int f = 0;
  for (int step = 0; step < f_count; ++step) {
    out.halfspaces_.push_back(h[facets[f]]);
    f = next[f];
  }
  SP_CHECK(f == 0);
  return out;
}

SphericalPolygon SphericalPolygon::Clip(const Vec3& h) const {
  SP_CHECK(IsFinite(h));
  if (IsZero(h) || kind_ == Kind::kEmpty) return *this;
  if (kind_ != Kind::kProper) {
    std::vector<Vec3> all = halfspaces_;
    all.push_back(h);
    return Analyze(std::move(all));
  }
  const std::vector<Vec3>& e = halfspaces_;
  const int k = static_cast<int>(e.size());
  // s[i]: sign of h at vertex i = e[i] x e[i+1] (between edge i and edge i+1).
  std::vector<int> s(k);
  bool any_pos = false;
  bool any_neg = false;
  for (int i = 0; i < k; ++i) {
    s[i] = OrientationSign(e[i], e[(i + 1) % k], h);
    any_pos = any_pos || s[i] > 0;
    any_neg = any_neg || s[i] < 0;
  }
  if (!any_neg) return *this;  // the polygon is the cone over its vertices: h is redundant
  if (!any_pos) {
    std::vector<Vec3> all = e;
    all.push_back(h);
    if (std::all_of(s.begin(), s.end(), [](int x) { return x < 0; })) {
      SphericalPolygon empty;
      empty.kind_ = Kind::kEmpty;
      empty.halfspaces_ = std::move(all);
      return empty;
    }
    return Analyze(std::move(all));  // collapses to a vertex or an edge
  }
  // Edge i runs from vertex i-1 to vertex i; it survives if one of its ends is strictly inside.
  // The survivors are contiguous; h closes the cycle after the last one.
  int j = 0;
  while (!(s[j] > 0 && s[(j + 1) % k] <= 0)) ++j;
  SphericalPolygon out;
  out.kind_ = Kind::kProper;
  out.halfspaces_.reserve(k + 1);
  for (int c = 0; c < k; ++c) {
    const int i = (j + 2 + c) % k;
    if (s[(i + k - 1) % k] > 0 || s[i] > 0) out.halfspaces_.push_back(e[i]);
  }
  out.halfspaces_.push_back(h);
  return out;
}

SphericalPolygon SphericalPolygon::Intersect(const SphericalPolygon& other) const {
  if (kind_ == Kind::kEmpty) return *this;
  if (other.kind_ == Kind::kEmpty) return other;
  if (kind_ == Kind::kSphere) return other;
  if (other.kind_ == Kind::kSphere) return *this;
  // Clip the proper polygon (if any) by the other's constraints: O(k) per constraint.
  const bool this_first =
      kind_ == Kind::kProper && (other.kind_ != Kind::kProper || halfspaces_.size() >= other.halfspaces_.size());
  const SphericalPolygon& base = this_first ? *this : other;
  const SphericalPolygon& cut = this_first ? other : *this;
  if (base.kind_ != Kind::kProper) {
    std::vector<Vec3> all = halfspaces_;
    all.insert(all.end(), other.halfspaces_.begin(), other.halfspaces_.end());
    return Analyze(std::move(all));
  }
  SphericalPolygon result = base;
  for (const Vec3& h : cut.halfspaces_) {
    result = result.Clip(h);
    if (result.IsEmpty()) break;
  }
  return result;
}

bool SphericalPolygon::Contains(const Vec3& d) const {
  if (kind_ == Kind::kEmpty || IsZero(d)) return false;
  for (const Vec3& h : halfspaces_) {
    if (DotSign(h, d) < 0) return false;
  }
  return true;
}

std::vector<Vec3> SphericalPolygon::Vertices() const {
  std::vector<Vec3> out;
  if (kind_ == Kind::kProper) {
    const size_t k = halfspaces_.size();
    for (size_t i = 0; i < k; ++i) {
      out.push_back(Normalized(Cross(halfspaces_[i], halfspaces_[(i + 1) % k])));
    }
    return out;
  }
  if (kind_ != Kind::kDegenerate) return out;
  for (const SymbolicVertex& v : EnumerateVertices(halfspaces_)) {
    out.push_back(Normalized(Cross(halfspaces_[v.p], halfspaces_[v.q])));
  }
  return out;
}

std::optional<Vec3> SphericalPolygon::ClosestPoint(const Vec3& target) const {
  SP_CHECK(IsFinite(target));
  if (kind_ == Kind::kEmpty) return std::nullopt;
  if (kind_ == Kind::kSphere) {
    return IsZero(target) ? Vec3{0, 0, 1} : Normalized(target);
  }
  if (!IsZero(target) && Contains(target)) return Normalized(target);
  // Appendix B / KKT: the maximiser of target . N lies on an edge (the projection of target onto
  // the edge's plane) or at a vertex. Feasibility of each candidate is decided exactly.
  std::optional<Vec3> best;
  double best_value = 0.0;
  auto consider = [&](const Vec3& candidate) {
    const Vec3 n = Normalized(candidate);
    const double value = Dot(target, n);
    if (!best || value > best_value) {
      best = n;
      best_value = value;
    }
  };
  const std::vector<Vec3>& e = halfspaces_;
  const int k = static_cast<int>(e.size());
  const bool zero_target = IsZero(target);
  if (kind_ == Kind::kProper) {
    for (int i = 0; i < k; ++i) {
      const Vec3& prev = e[(i + k - 1) % k];
      const Vec3& next = e[(i + 1) % k];
      if (!zero_target && !AreParallel(e[i], target) && CrossDotSign(e[i], target, e[i], prev) >= 0 &&
          CrossDotSign(e[i], target, e[i], next) >= 0) {
        consider(Cross(Cross(e[i], target), e[i]));
      }
      consider(Cross(e[i], next));
    }
    return best;
  }
  // Degenerate regions have few constraints: test every candidate against all of them.
  for (int i = 0; i < k && !zero_target; ++i) {
    if (AreParallel(e[i], target)) continue;
    bool ok = true;
    for (int c = 0; c < k && ok; ++c) ok = CrossDotSign(e[i], target, e[i], e[c]) >= 0;
    if (ok) consider(Cross(Cross(e[i], target), e[i]));
  }
  for (const SymbolicVertex& v : EnumerateVertices(e)) consider(Cross(e[v.p], e[v.q]));
  if (best) return best;
  // No vertex and no usable projection: a hemisphere or great circle whose pole is parallel to
  // target. The best points then lie on the constraint circle (value 0) or at the pole; try
  // both kinds, each exactly inside.
  const Vec3 axes[3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  for (const Vec3& h : e) {
    if (Contains(h)) consider(h);
    for (const Vec3& axis : axes) {
      const Vec3 c = Cross(h, axis);
      if (!IsZero(c) && Contains(c)) consider(c);
    }
  }
  if (best) return best;
  SP_CHECK(false);  // a non-empty region always has a vertex, a projection or one of these
  return std::nullopt;
}

}  // namespace sp
