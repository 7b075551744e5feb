// Brute-force twin of core/visibility/accessibility_oracle.h for tests: the definition of
// docs/ACCESSIBILITY.md evaluated with double-precision segment-to-triangle distances over all
// triangles, with the same tolerance policy (delta, c = p + max(r, delta) n, clearance
// max(r - delta, 0), condition 1 as d . n >= -delta / D with D twice the largest distance of a
// vertex from the vertices' mean). Each answer also says whether it is a near-tangent tie: a clearance within
// `tie` of the required one, or for r = 0 a ray that passes within `tie` of an edge.
#ifndef SETUP_PLANNER_TESTS_VISIBILITY_BRUTE_FORCE_ACCESS_H_
#define SETUP_PLANNER_TESTS_VISIBILITY_BRUTE_FORCE_ACCESS_H_

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/mesh/triangle_mesh.h"
#include "core/visibility/tool.h"

namespace sp::testing {

inline double PointSegmentDistance2(const Vec3& q, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const double len2 = SquaredNorm(ab);
  const double t = len2 > 0 ? std::clamp(Dot(q - a, ab) / len2, 0.0, 1.0) : 0.0;
  return SquaredNorm(q - (a + ab * t));
}

// Ericson 5.1.5 by projection: exact enough in double for these tests.
inline double PointTriangleDistance2(const Vec3& q, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 n = Cross(b - a, c - a);
  const double n2 = SquaredNorm(n);
  double best =
      std::min({PointSegmentDistance2(q, a, b), PointSegmentDistance2(q, b, c), PointSegmentDistance2(q, c, a)});
  if (n2 > 0) {
    const double s = Dot(q - a, n) / n2;
    const Vec3 foot = q - n * s;
    const bool inside = Dot(Cross(b - a, foot - a), n) >= 0 && Dot(Cross(c - b, foot - b), n) >= 0 &&
                        Dot(Cross(a - c, foot - c), n) >= 0;
    if (inside) best = std::min(best, SquaredNorm(q - foot));
  }
  return best;
}

// Squared distance between segments p1q1 and p2q2 (Ericson 5.1.9).
inline double SegmentSegmentDistance2(const Vec3& p1, const Vec3& q1, const Vec3& p2, const Vec3& q2) {
  const Vec3 d1 = q1 - p1, d2 = q2 - p2, r = p1 - p2;
  const double a = Dot(d1, d1), e = Dot(d2, d2), f = Dot(d2, r);
  double s = 0, t = 0;
  if (a <= 0 && e <= 0) return SquaredNorm(r);
  if (a <= 0) {
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = Dot(d1, r);
    if (e <= 0) {
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = Dot(d1, d2);
      const double denom = a * e - b * b;
      s = denom > 0 ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0) {
        t = 0;
        s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1) {
        t = 1;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  return SquaredNorm((p1 + d1 * s) - (p2 + d2 * t));
}

// If segment s0s1 crosses triangle abc, the crossing point's distance to the triangle's
// boundary (>= 0); otherwise -1.
inline double SegmentCrossingDepth(const Vec3& s0, const Vec3& s1, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 n = Cross(b - a, c - a);
  if (SquaredNorm(n) == 0) return -1;
  const double d0 = Dot(s0 - a, n), d1 = Dot(s1 - a, n);
  if ((d0 > 0 && d1 > 0) || (d0 < 0 && d1 < 0) || d0 == d1) return -1;
  const Vec3 x = s0 + (s1 - s0) * (d0 / (d0 - d1));
  const bool inside =
      Dot(Cross(b - a, x - a), n) >= 0 && Dot(Cross(c - b, x - b), n) >= 0 && Dot(Cross(a - c, x - c), n) >= 0;
  if (!inside) return -1;
  return std::sqrt(
      std::min({PointSegmentDistance2(x, a, b), PointSegmentDistance2(x, b, c), PointSegmentDistance2(x, c, a)}));
}

inline double SegmentTriangleDistance(const Vec3& s0, const Vec3& s1, const Vec3& a, const Vec3& b, const Vec3& c) {
  if (SegmentCrossingDepth(s0, s1, a, b, c) >= 0) return 0.0;
  const double d2 = std::min({SegmentSegmentDistance2(s0, s1, a, b), SegmentSegmentDistance2(s0, s1, b, c),
                              SegmentSegmentDistance2(s0, s1, c, a), PointTriangleDistance2(s0, a, b, c),
                              PointTriangleDistance2(s1, a, b, c)});
  return std::sqrt(d2);
}

enum class Verdict { kBlocked, kAccessible, kTie };

struct BruteForceAccess {
  const TriangleMesh* mesh;
  ToolSpec tool;
  double delta;          // the documented tolerance
  double grazing_slope;  // delta / D: condition 1 is d . n >= -grazing_slope
  double tie;            // half-width of the tie band
  Vec3 lo, hi;

  BruteForceAccess(const TriangleMesh& m, const ToolSpec& t, double relative_to_radius = 1e-3,
                   double relative_to_extent = 1e-5, double tie_band = 0.0, double absolute = 0.0)
      : mesh(&m), tool(t) {
    lo = hi = m.vertices[m.faces[0][0]];
    double max_abs = 0;
    for (const Vec3& v : m.vertices) {
      for (int k = 0; k < 3; ++k) {
        lo[k] = std::min(lo[k], v[k]);
        hi[k] = std::max(hi[k], v[k]);
        max_abs = std::max(max_abs, std::fabs(v[k]));
      }
    }
    const double extent = std::max(Norm(hi - lo), max_abs);
    delta = std::max({relative_to_radius * t.radius, relative_to_extent * extent, absolute});
    Vec3 mean{0, 0, 0};
    for (const Vec3& v : m.vertices) mean = mean + v;
    mean = mean * (1.0 / static_cast<double>(m.vertices.size()));
    double max2 = 0;
    for (const Vec3& v : m.vertices) max2 = std::max(max2, SquaredNorm(v - mean));
    grazing_slope = max2 > 0 ? delta / (2.0 * std::sqrt(max2)) : 0.0;
    // A third of delta: the own face stays delta away, so it never falls in the band.
    tie = tie_band > 0 ? tie_band : 0.3 * delta;
  }

  // Verdict for the swept ball of clearance `clearance` from `start` along d over [0, length]
  // (length 0 = beyond the part).
  Verdict Swept(const Vec3& start, const Vec3& d, double clearance, double length) const {
    const double far =
        length > 0 ? length : Norm(start - (lo + hi) * 0.5) + Norm(hi - lo) + tool.radius + tool.holder_radius + 1.0;
    const Vec3 end = start + d * far;
    bool tie_seen = false;
    for (const Face& t : mesh->faces) {
      const Vec3 &a = mesh->vertices[t[0]], &b = mesh->vertices[t[1]], &c = mesh->vertices[t[2]];
      if (clearance > 0) {
        const double m = SegmentTriangleDistance(start, end, a, b, c);
        if (m < clearance - tie) return Verdict::kBlocked;
        if (m <= clearance + tie) tie_seen = true;
      } else {
        if (SegmentCrossingDepth(start, end, a, b, c) >= tie) return Verdict::kBlocked;
        if (SegmentTriangleDistance(start, end, a, b, c) < tie) tie_seen = true;
      }
    }
    return tie_seen ? Verdict::kTie : Verdict::kAccessible;
  }

  Verdict Start(const Vec3& centre, double clearance) const {
    if (clearance <= 0) return Verdict::kAccessible;
    bool tie_seen = false;
    for (const Face& t : mesh->faces) {
      const double m =
          std::sqrt(PointTriangleDistance2(centre, mesh->vertices[t[0]], mesh->vertices[t[1]], mesh->vertices[t[2]]));
      if (m < clearance - tie) return Verdict::kBlocked;
      if (m <= clearance + tie) tie_seen = true;
    }
    return tie_seen ? Verdict::kTie : Verdict::kAccessible;
  }

  Verdict Access(const Vec3& p, const Vec3& normal, const Vec3& direction) const {
    const Vec3 n = Normalized(normal), d = Normalized(direction);
    if (!(Dot(d, n) >= -grazing_slope)) return Verdict::kBlocked;
    const double clearance = std::max(tool.radius - delta, 0.0);
    const Vec3 c = p + n * std::max(tool.radius, delta);
    const Verdict start = Start(c, clearance);
    if (start == Verdict::kBlocked) return start;
    const Verdict body = Swept(c, d, clearance, tool.length);
    if (body == Verdict::kBlocked) return body;
    Verdict holder = Verdict::kAccessible;
    if (tool.length > 0 && tool.holder_radius > 0) {
      const Vec3 hs = c + d * tool.length;
      const double hc = std::max(tool.holder_radius - delta, 0.0);
      holder = Start(hs, hc);
      if (holder == Verdict::kBlocked) return holder;
      const Verdict hb = Swept(hs, d, hc, 0.0);
      if (hb != Verdict::kAccessible) holder = hb;
      if (holder == Verdict::kBlocked) return holder;
    }
    if (start == Verdict::kTie || body == Verdict::kTie || holder == Verdict::kTie) {
      return Verdict::kTie;
    }
    return Verdict::kAccessible;
  }
};

}  // namespace sp::testing

#endif  // SETUP_PLANNER_TESTS_VISIBILITY_BRUTE_FORCE_ACCESS_H_
