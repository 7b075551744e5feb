#include "core/plan/part_frame.h"

#include <tbb/parallel_sort.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>

#include "core/plan/face_assignment.h"

namespace sp {
namespace {

struct Region {
  Vec3 seed;  // normal of the region's first (largest) face
  Vec3 sum;   // area-weighted normal sum
  double area = 0.0;
  // Area-weighted sums of the faces' offsets o = seed . (centroid - vertex mean) and of o^2: a
  // region of several parallel planes (a top face and a pocket floor) has a spread of offsets.
  double offset_sum = 0.0;
  double offset2_sum = 0.0;
  int64_t faces = 0;
  double Spread() const {
    const double mean = offset_sum / area;
    return std::max(0.0, offset2_sum / area - mean * mean);
  }
};

// Areas (and spreads) this close relative to each other are equal: a part turned and rounded to
// float changes them by about 1e-7 relative, and which of two equal regions comes first must not
// be decided by that.
constexpr double kFrameTieRelative = 1e-5;

bool Tied(double a, double b) { return std::abs(a - b) <= kFrameTieRelative * std::max(std::abs(a), std::abs(b)); }

// Region a before region b: larger area; among equal areas, the larger spread of offsets (the
// side with the features of a part whose opposite sides are equally large), then more faces;
// then the earlier seed (a true symmetry, or round-off).
bool Before(const Region& a, int32_t ia, const Region& b, int32_t ib, double size2) {
  if (!Tied(a.area, b.area)) return a.area > b.area;
  const double sa = a.Spread(), sb = b.Spread();
  if (std::abs(sa - sb) > kFrameTieRelative * size2) return sa > sb;
  if (a.faces != b.faces) return a.faces > b.faces;
  return ia < ib;
}

// Cells of side 2 kFrameGroupAngle on each coordinate of the unit normal: a normal within
// kFrameGroupAngle of a seed lies in the seed's cell or a neighbouring one. The grid only finds
// candidates; the angle test decides, so the grouping does not depend on the file's axes.
constexpr double kCell = 2 * kFrameGroupAngle;

uint64_t CellKey(int64_t i, int64_t j, int64_t k) {
  return (static_cast<uint64_t>(i) << 42) ^ (static_cast<uint64_t>(j) << 21) ^ static_cast<uint64_t>(k);
}

}  // namespace

PartFrame ComputePartFrame(const FaceFrame& faces) {
  PartFrame frame;
  std::vector<uint32_t> order;
  double total = 0.0;
  for (size_t f = 0; f < faces.areas.size(); ++f) {
    if (!faces.valid[f] || !(faces.areas[f] > 0)) continue;
    order.push_back(static_cast<uint32_t>(f));
    total += faces.areas[f];
  }
  if (order.empty()) return frame;
  Vec3 mean{0, 0, 0};
  for (const uint32_t f : order) mean += faces.centroids[f];
  mean = mean * (1.0 / static_cast<double>(order.size()));
  double size2 = 0.0;  // squared size of the part, the scale of the offsets' spread
  for (const uint32_t f : order) size2 = std::max(size2, SquaredNorm(faces.centroids[f] - mean));
  // Largest area first, ties by index: a total order, so the parallel sort is deterministic.
  tbb::parallel_sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) {
    return faces.areas[a] != faces.areas[b] ? faces.areas[a] > faces.areas[b] : a < b;
  });
  const double cos_group = std::cos(kFrameGroupAngle);
  std::vector<Region> regions;
  // Seeds by cell: an open-addressing table (linear probing, at most half full) from a cell's
  // key to its latest seed, and per seed the cell's previous one (-1 ends). Curved parts start a
  // region at nearly every face, so the table avoids a node allocation per region.
  size_t capacity = 16;
  while (capacity < 2 * order.size()) capacity *= 2;
  constexpr uint64_t kNoKey = ~uint64_t{0};
  std::vector<uint64_t> table_key(capacity, kNoKey);
  std::vector<int32_t> table_seed(capacity, -1);
  auto slot_of = [&](uint64_t key) {
    size_t at = static_cast<size_t>((key * 0x9E3779B97F4A7C15ull) >> 20) & (capacity - 1);
    while (table_key[at] != kNoKey && table_key[at] != key) at = (at + 1) & (capacity - 1);
    return at;
  };
  std::vector<int32_t> previous_seed;
  regions.reserve(order.size() / 8 + 16);
  previous_seed.reserve(order.size() / 8 + 16);
  for (const uint32_t f : order) {
    const Vec3& n = faces.normals[f];
    // A seed within kFrameGroupAngle differs by less than half a cell in each coordinate, so it
    // is in n's cell or the neighbour on the nearer side: 8 cells, not 27.
    int64_t cell[3], side[3];
    for (int a = 0; a < 3; ++a) {
      const double u = (n[a] + 1.0) / kCell;
      cell[a] = static_cast<int64_t>(std::floor(u));
      side[a] = u - static_cast<double>(cell[a]) < 0.5 ? -1 : 1;
    }
    int32_t joined = -1;
    // The earliest seed within the angle (seeds are in face order, so the lowest index).
    for (int corner = 0; corner < 8; ++corner) {
      const uint64_t key = CellKey(cell[0] + (corner & 1 ? side[0] : 0), cell[1] + (corner & 2 ? side[1] : 0),
                                   cell[2] + (corner & 4 ? side[2] : 0));
      const size_t at = slot_of(key);
      if (table_key[at] == kNoKey) continue;
      for (int32_t r = table_seed[at]; r >= 0; r = previous_seed[r]) {
        if ((joined < 0 || r < joined) && Dot(regions[r].seed, n) >= cos_group) joined = r;
      }
    }
    if (joined < 0) {
      joined = static_cast<int32_t>(regions.size());
      regions.push_back({n, {0, 0, 0}, 0.0});
      const uint64_t key = CellKey(cell[0], cell[1], cell[2]);
      const size_t at = slot_of(key);
      table_key[at] = key;
      previous_seed.push_back(table_seed[at]);
      table_seed[at] = joined;
    }
    Region& r = regions[joined];
    const double o = Dot(r.seed, faces.centroids[f] - mean);
    r.sum += faces.areas[f] * n;
    r.area += faces.areas[f];
    r.offset_sum += faces.areas[f] * o;
    r.offset2_sum += faces.areas[f] * o * o;
    ++r.faces;
  }
  std::vector<int32_t> large;
  for (size_t r = 0; r < regions.size(); ++r) {
    if (regions[r].area >= kFramePlanarShare * total && Norm(regions[r].sum) > 0) {
      large.push_back(static_cast<int32_t>(r));
    }
  }
  if (large.empty()) return frame;  // no planar faces to go by: the file's axes
  // The first region by Before(), among those `allowed`, by a scan (Before's tolerance is not a
  // strict ordering, so no sort).
  auto first = [&](auto allowed) {
    int32_t best = -1;
    for (const int32_t r : large) {
      if (allowed(r) && (best < 0 || Before(regions[r], r, regions[best], best, size2))) best = r;
    }
    return best;
  };
  const int32_t z_region = first([](int32_t) { return true; });
  const Vec3 z = Normalized(regions[z_region].sum);
  const double cos_second = std::cos(kFrameSecondAxisAngle);
  const int32_t x_region = first([&](int32_t r) { return std::abs(Dot(Normalized(regions[r].sum), z)) <= cos_second; });
  Vec3 x{0, 0, 0};
  if (x_region >= 0) {
    const Vec3 n = Normalized(regions[x_region].sum);
    x = Normalized(n - z * Dot(n, z));
  }
  if (SquaredNorm(x) == 0.0) {
    // One planar direction only (a disc, a dome on a flat base): the file axis least aligned
    // with z gives x, the rest of the frame turning about z is the part's own freedom.
    const Vec3 axes[3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    int least = 0;
    for (int k = 1; k < 3; ++k) {
      if (std::abs(Dot(axes[k], z)) < std::abs(Dot(axes[least], z))) least = k;
    }
    x = Normalized(axes[least] - z * Dot(axes[least], z));
  }
  frame.z = z;
  frame.x = x;
  frame.y = Normalized(Cross(z, x));
  frame.from_planar_faces = true;
  return frame;
}

double NearestFrameAxis(const PartFrame& frame, const Vec3& d, std::string* name) {
  const Vec3 axes[3] = {frame.x, frame.y, frame.z};
  int best = 0;
  double best_c = Dot(d, axes[0]);
  for (int k = 1; k < 3; ++k) {
    const double c = Dot(d, axes[k]);
    if (std::abs(c) > std::abs(best_c)) best = k, best_c = c;
  }
  *name = std::string(best_c < 0 ? "-" : "+") + "XYZ"[best];
  return AngleBetween(d, best_c < 0 ? axes[best] * -1.0 : axes[best]);
}

std::vector<Vec3> FrameAxisDirections(const PartFrame& frame) {
  return {frame.x, frame.x * -1.0, frame.y, frame.y * -1.0, frame.z, frame.z * -1.0};
}

}  // namespace sp
