#include "core/mesh/build_mesh.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <unordered_map>

#include "absl/strings/str_cat.h"

namespace sp {
namespace {

struct BitKey {
  uint64_t x, y, z;
  bool operator==(const BitKey& o) const { return x == o.x && y == o.y && z == o.z; }
};
struct BitKeyHash {
  size_t operator()(const BitKey& k) const {
    uint64_t h = k.x * 0x9E3779B97F4A7C15ull;
    h ^= k.y + 0x7F4A7C159E3779B9ull + (h << 6) + (h >> 2);
    h ^= k.z + 0x94D049BB133111EBull + (h << 6) + (h >> 2);
    return static_cast<size_t>(h);
  }
};

uint64_t Bits(double v) {
  if (v == 0.0) v = 0.0;  // -0 and +0 are the same position
  uint64_t b;
  std::memcpy(&b, &v, sizeof(b));
  return b;
}

// A finaliser (MurmurHash3's fmix64) so that the low bits, which index the table, depend on all
// bits: coordinates on a coarse grid leave the low bits of BitKeyHash nearly constant.
uint64_t Mix(uint64_t h) {
  h ^= h >> 33;
  h *= 0xFF51AFD7ED558CCDull;
  h ^= h >> 33;
  h *= 0xC4CEB9FE1A85EC53ull;
  h ^= h >> 33;
  return h;
}

// Representative point index for every input point, bit-exact: the first point with the same
// position. An open-addressing table of point indices (linear probing, at most half full): the
// representative depends only on the input order, never on the hash.
std::vector<int32_t> WeldExact(const std::vector<Vec3>& points) {
  size_t slots = 16;
  while (slots < 2 * points.size()) slots *= 2;
  const size_t mask = slots - 1;
  std::vector<int32_t> table(slots, -1);
  std::vector<int32_t> rep(points.size());
  for (size_t i = 0; i < points.size(); ++i) {
    const Vec3& p = points[i];
    const BitKey key{Bits(p.x), Bits(p.y), Bits(p.z)};
    size_t slot = Mix(BitKeyHash()(key)) & mask;
    while (true) {
      const int32_t r = table[slot];
      if (r < 0) {
        table[slot] = static_cast<int32_t>(i);
        rep[i] = static_cast<int32_t>(i);
        break;
      }
      const Vec3& q = points[r];
      if (BitKey{Bits(q.x), Bits(q.y), Bits(q.z)} == key) {
        rep[i] = r;
        break;
      }
      slot = (slot + 1) & mask;
    }
  }
  return rep;
}

struct CellKey {
  int64_t x, y, z;
  bool operator==(const CellKey& o) const { return x == o.x && y == o.y && z == o.z; }
};
struct CellKeyHash {
  size_t operator()(const CellKey& k) const {
    return BitKeyHash()(BitKey{static_cast<uint64_t>(k.x), static_cast<uint64_t>(k.y), static_cast<uint64_t>(k.z)});
  }
};

// Greedy in input order: a point joins the earliest representative within `tol`, else becomes one.
std::vector<int32_t> WeldWithin(const std::vector<Vec3>& points, const Vec3& origin, double tol) {
  std::unordered_map<CellKey, std::vector<int32_t>, CellKeyHash> grid;
  std::vector<int32_t> rep(points.size());
  const double tol2 = tol * tol;
  // Clamped so a tiny tolerance or a huge extent cannot overflow int64; the clamp is monotone and
  // never moves two neighbouring cells more than one apart, so the 27-cell search stays exact.
  auto index = [&](double offset) {
    const double c = std::clamp(std::floor(offset / tol), -4.0e18, 4.0e18);
    return static_cast<int64_t>(c);
  };
  auto cell_of = [&](const Vec3& p) {
    return CellKey{index(p.x - origin.x), index(p.y - origin.y), index(p.z - origin.z)};
  };
  for (size_t i = 0; i < points.size(); ++i) {
    const Vec3& p = points[i];
    const CellKey c = cell_of(p);
    int32_t best = -1;
    for (int64_t dx = -1; dx <= 1; ++dx) {
      for (int64_t dy = -1; dy <= 1; ++dy) {
        for (int64_t dz = -1; dz <= 1; ++dz) {
          auto it = grid.find({c.x + dx, c.y + dy, c.z + dz});
          if (it == grid.end()) continue;
          for (int32_t r : it->second) {
            if (SquaredNorm(points[r] - p) <= tol2 && (best < 0 || r < best)) best = r;
          }
        }
      }
    }
    if (best < 0) {
      best = static_cast<int32_t>(i);
      grid[c].push_back(best);
    }
    rep[i] = best;
  }
  return rep;
}

}  // namespace

absl::StatusOr<BuiltMesh> BuildTriangleMesh(const PolygonSoup& soup, const WeldOptions& options,
                                            const std::string& source_name) {
  if (soup.polygon_count() == 0) {
    return absl::InvalidArgumentError(absl::StrCat(source_name, ": the mesh contains no faces"));
  }
  if (!(options.relative_tolerance >= 0.0) || !std::isfinite(options.relative_tolerance)) {
    return absl::InvalidArgumentError(
        absl::StrCat("weld tolerance ", options.relative_tolerance, " must be a finite number >= 0"));
  }
  Vec3 lo = soup.points.empty() ? Vec3{} : soup.points[0];
  Vec3 hi = lo;
  for (const Vec3& p : soup.points) {
    for (int c = 0; c < 3; ++c) {
      lo[c] = std::min(lo[c], p[c]);
      hi[c] = std::max(hi[c], p[c]);
    }
  }
  const double tol = options.relative_tolerance * Norm(hi - lo);
  const std::vector<int32_t> rep = tol > 0.0 ? WeldWithin(soup.points, lo, tol) : WeldExact(soup.points);

  BuiltMesh out;
  out.input_points = static_cast<int64_t>(soup.points.size());
  out.polygons = soup.polygon_count();
  // Exact sizes up front: no growth copies, no slack capacity kept for the whole plan.
  int64_t triangles = 0;
  for (int64_t k = 0; k < soup.polygon_count(); ++k) {
    triangles += std::max<int64_t>(0, soup.polygon_offsets[k + 1] - soup.polygon_offsets[k] - 2);
  }
  out.mesh.faces.reserve(static_cast<size_t>(triangles));
  out.face_polygon.reserve(static_cast<size_t>(triangles));
  std::vector<int32_t> new_index(soup.points.size(), -1);
  size_t used = 0;
  for (int32_t point : soup.polygon_indices) {
    int32_t& slot = new_index[rep[point]];
    used += slot < 0;
    slot = 0;
  }
  out.mesh.vertices.reserve(used);
  std::fill(new_index.begin(), new_index.end(), -1);
  auto vertex_of = [&](int32_t point) {
    const int32_t r = rep[point];
    if (new_index[r] < 0) {
      new_index[r] = static_cast<int32_t>(out.mesh.vertices.size());
      out.mesh.vertices.push_back(soup.points[r]);
    }
    return new_index[r];
  };
  for (int64_t k = 0; k < soup.polygon_count(); ++k) {
    const int64_t begin = soup.polygon_offsets[k];
    const int64_t end = soup.polygon_offsets[k + 1];
    const int32_t v0 = vertex_of(soup.polygon_indices[begin]);
    int32_t prev = vertex_of(soup.polygon_indices[begin + 1]);
    for (int64_t j = begin + 2; j < end; ++j) {
      const int32_t cur = vertex_of(soup.polygon_indices[j]);
      out.mesh.faces.push_back({v0, prev, cur});
      out.face_polygon.push_back(k);
      prev = cur;
    }
  }
  return out;
}

}  // namespace sp
