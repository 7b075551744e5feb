#include "core/gauss_image/gauss_image.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <random>
#include <unordered_map>

#include "absl/strings/str_cat.h"
#include "core/common/status_macros.h"
#include "tbb/parallel_for.h"

namespace sp {
namespace {

// Distinct normals (bit-exact) with their summed weight; prismatic CAD parts have few.
struct DistinctNormals {
  std::vector<Vec3> normals;
  std::vector<double> weights;
  std::vector<int32_t> of_sample;  // #samples -> distinct index
};

DistinctNormals MergeIdentical(const std::vector<Vec3>& normals, const std::vector<double>& weights) {
  struct Key {
    uint64_t b[3];
    bool operator==(const Key& o) const { return b[0] == o.b[0] && b[1] == o.b[1] && b[2] == o.b[2]; }
  };
  struct KeyHash {
    size_t operator()(const Key& k) const {
      return static_cast<size_t>(k.b[0] * 0x9E3779B97F4A7C15ull ^ (k.b[1] + 0x632BE59BD9B4E019ull) * 31 ^
                                 k.b[2] * 0x94D049BB133111EBull);
    }
  };
  DistinctNormals out;
  std::unordered_map<Key, int32_t, KeyHash> index;
  out.of_sample.resize(normals.size());
  for (size_t i = 0; i < normals.size(); ++i) {
    Key k;
    for (int c = 0; c < 3; ++c) {
      double v = normals[i][c];
      if (v == 0.0) v = 0.0;
      std::memcpy(&k.b[c], &v, sizeof(v));
    }
    auto [it, inserted] = index.emplace(k, static_cast<int32_t>(out.normals.size()));
    if (inserted) {
      out.normals.push_back(normals[i]);
      out.weights.push_back(0.0);
    }
    out.weights[it->second] += weights[i];
    out.of_sample[i] = it->second;
  }
  return out;
}

// Uniform double in [0, 1) from the engine's raw bits: identical on every platform for a seed.
double Uniform(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

double Dist(const Vec3& a, const Vec3& b) { return Norm(a - b); }

// k-means++ seeding, weighted by area: P(x) proportional to w(x) * D(x)^2.
std::vector<Vec3> SeedCenters(const DistinctNormals& d, int k, uint64_t seed) {
  std::mt19937_64 rng(seed);
  const size_t n = d.normals.size();
  auto pick = [&](const std::vector<double>& mass) -> int64_t {
    double total = 0.0;
    for (double m : mass) total += m;
    if (!(total > 0.0)) return -1;
    const double target = Uniform(rng) * total;
    double acc = 0.0;
    for (size_t i = 0; i < n; ++i) {
      acc += mass[i];
      if (acc > target && mass[i] > 0.0) return static_cast<int64_t>(i);
    }
    for (size_t i = n; i-- > 0;) {
      if (mass[i] > 0.0) return static_cast<int64_t>(i);
    }
    return -1;
  };
  std::vector<double> weights = d.weights;
  // Zero total weight (all samples weightless): seed uniformly instead.
  double total = 0.0;
  for (double w : weights) total += w;
  if (!(total > 0.0)) std::fill(weights.begin(), weights.end(), 1.0);
  std::vector<Vec3> centers;
  int64_t first = pick(weights);
  centers.push_back(d.normals[first]);
  std::vector<double> d2(n), mass(n);
  for (size_t i = 0; i < n; ++i) d2[i] = SquaredNorm(d.normals[i] - centers[0]);
  while (static_cast<int>(centers.size()) < k) {
    for (size_t i = 0; i < n; ++i) mass[i] = weights[i] * d2[i];
    const int64_t next = pick(mass);
    if (next < 0) break;  // every normal coincides with a centre
    centers.push_back(d.normals[next]);
    for (size_t i = 0; i < n; ++i) d2[i] = std::min(d2[i], SquaredNorm(d.normals[i] - centers.back()));
  }
  return centers;
}

// Lloyd iterations with Hamerly's bounds (Euclidean chord distance is monotone in the angle, so
// nearest-by-chord is nearest-by-angle). Returns the assignment of each distinct normal.
absl::StatusOr<std::vector<int32_t>> SphericalKMeans(const DistinctNormals& d, std::vector<Vec3>& centers,
                                                     int max_iterations, bool accelerate, const StopToken& stop,
                                                     int* iterations) {
  const size_t n = d.normals.size();
  const size_t k = centers.size();
  std::vector<int32_t> assign(n, 0);
  std::vector<double> upper(n, 0.0), lower(n, 0.0);
  std::vector<double> half_gap(k, 0.0), moved(k, 0.0);
  auto full_assign = [&](size_t i) {
    double best = std::numeric_limits<double>::infinity(), second = best;
    int32_t arg = 0;
    for (size_t c = 0; c < k; ++c) {
      const double dist = Dist(d.normals[i], centers[c]);
      if (dist < best) {
        second = best;
        best = dist;
        arg = static_cast<int32_t>(c);
      } else if (dist < second) {
        second = dist;
      }
    }
    assign[i] = arg;
    upper[i] = best;
    lower[i] = second;
  };
  tbb::parallel_for(size_t{0}, n, [&](size_t i) { full_assign(i); });
  *iterations = 0;
  bool any_changed = true;
  for (int iter = 0; iter < max_iterations && any_changed; ++iter) {
    SP_RETURN_IF_ERROR(stop.Check());
    ++*iterations;
    // Update: weighted mean direction of the members (sequential sum: deterministic).
    std::vector<Vec3> sums(k);
    for (size_t i = 0; i < n; ++i) sums[assign[i]] += d.weights[i] * d.normals[i];
    double max_moved = 0.0;
    for (size_t c = 0; c < k; ++c) {
      const double len = Norm(sums[c]);
      const Vec3 next = len > 0.0 ? sums[c] / len : centers[c];
      moved[c] = Dist(next, centers[c]);
      max_moved = std::max(max_moved, moved[c]);
      centers[c] = next;
    }
    for (size_t c = 0; c < k; ++c) {
      double nearest = std::numeric_limits<double>::infinity();
      for (size_t o = 0; o < k; ++o) {
        if (o != c) nearest = std::min(nearest, Dist(centers[c], centers[o]));
      }
      half_gap[c] = 0.5 * nearest;
    }
    std::vector<char> changed(n, 0);
    tbb::parallel_for(size_t{0}, n, [&](size_t i) {
      const int32_t before = assign[i];
      if (!accelerate) {
        full_assign(i);
      } else {
        upper[i] += moved[assign[i]];
        lower[i] -= max_moved;
        const double bound = std::max(half_gap[assign[i]], lower[i]);
        if (upper[i] <= bound) return;
        upper[i] = Dist(d.normals[i], centers[assign[i]]);
        if (upper[i] <= bound) return;
        full_assign(i);
      }
      changed[i] = assign[i] != before;
    });
    any_changed = std::any_of(changed.begin(), changed.end(), [](char c) { return c != 0; });
  }
  return assign;
}

struct GridGraph {
  std::vector<Vec3> points;
  std::vector<std::vector<int32_t>> neighbors;
};

GridGraph BuildGrid(int level) {
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  GridGraph g;
  g.points = {{-1, t, 0},  {1, t, 0},  {-1, -t, 0}, {1, -t, 0}, {0, -1, t},  {0, 1, t},
              {0, -1, -t}, {0, 1, -t}, {t, 0, -1},  {t, 0, 1},  {-t, 0, -1}, {-t, 0, 1}};
  std::vector<std::array<int32_t, 3>> faces = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                               {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                               {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                               {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (Vec3& p : g.points) p = Normalized(p);
  for (int s = 0; s < level; ++s) {
    std::map<std::pair<int32_t, int32_t>, int32_t> mid;
    auto midpoint = [&](int32_t a, int32_t b) {
      auto [it, inserted] = mid.emplace(std::minmax(a, b), 0);
      if (inserted) {
        it->second = static_cast<int32_t>(g.points.size());
        g.points.push_back(Normalized(g.points[a] + g.points[b]));
      }
      return it->second;
    };
    std::vector<std::array<int32_t, 3>> next;
    for (const auto& f : faces) {
      const int32_t ab = midpoint(f[0], f[1]), bc = midpoint(f[1], f[2]), ca = midpoint(f[2], f[0]);
      next.push_back({f[0], ab, ca});
      next.push_back({f[1], bc, ab});
      next.push_back({f[2], ca, bc});
      next.push_back({ab, bc, ca});
    }
    faces = std::move(next);
  }
  g.neighbors.resize(g.points.size());
  for (const auto& f : faces) {
    for (int k = 0; k < 3; ++k) g.neighbors[f[k]].push_back(f[(k + 1) % 3]);
  }
  return g;
}

// Nearest grid point by greedy ascent of the dot product over the grid's triangulation, which
// is the convex hull of the points (a spherical Delaunay triangulation), where greedy search
// ends at the true nearest vertex. Ties go to the lower index.
int32_t NearestGridPoint(const GridGraph& g, const Vec3& n) {
  int32_t best = 0;
  for (int32_t v = 1; v < 12; ++v) {
    if (Dot(g.points[v], n) > Dot(g.points[best], n)) best = v;
  }
  for (bool improved = true; improved;) {
    improved = false;
    for (int32_t v : g.neighbors[best]) {
      const double a = Dot(g.points[v], n), b = Dot(g.points[best], n);
      if (a > b || (a == b && v < best)) {
        best = v;
        improved = true;
      }
    }
  }
  return best;
}

int GridLevelFor(int clusters) {
  int level = 0;
  // Closest count 10 * 4^L + 2 to `clusters` on a log scale.
  while (level < 7) {
    const double here = 10.0 * std::pow(4.0, level) + 2, next = 10.0 * std::pow(4.0, level + 1) + 2;
    if (std::abs(std::log(next / clusters)) >= std::abs(std::log(here / clusters))) break;
    ++level;
  }
  return level;
}

}  // namespace

std::vector<Vec3> GeodesicGridPoints(int level) { return BuildGrid(level).points; }

absl::StatusOr<GaussImage> BuildGaussImage(const std::vector<Vec3>& normals, const std::vector<double>& weights,
                                           const GaussImageOptions& options, const StopToken& stop) {
  if (normals.size() != weights.size()) {
    return absl::InvalidArgumentError(
        absl::StrCat("gauss image: ", normals.size(), " normals but ", weights.size(), " weights"));
  }
  if (options.clusters < 1) {
    return absl::InvalidArgumentError(absl::StrCat("clusters must be >= 1, got ", options.clusters));
  }
  for (size_t i = 0; i < normals.size(); ++i) {
    if (!IsFinite(normals[i]) || std::abs(Norm(normals[i]) - 1.0) > 1e-6) {
      return absl::InvalidArgumentError(absl::StrCat("gauss image: sample ", i, " normal is not a unit vector"));
    }
    if (!(weights[i] >= 0.0) || !std::isfinite(weights[i])) {
      return absl::InvalidArgumentError(
          absl::StrCat("gauss image: sample ", i, " weight ", weights[i], " is negative or not finite"));
    }
  }
  GaussImage image;
  if (normals.empty()) return image;
  const DistinctNormals distinct = MergeIdentical(normals, weights);
  std::vector<int32_t> cluster_of_distinct;
  size_t cluster_count = 0;
  if (options.method == GaussImageMethod::kGeodesicGrid) {
    const GridGraph grid = BuildGrid(GridLevelFor(options.clusters));
    cluster_of_distinct.resize(distinct.normals.size());
    tbb::parallel_for(size_t{0}, distinct.normals.size(),
                      [&](size_t i) { cluster_of_distinct[i] = NearestGridPoint(grid, distinct.normals[i]); });
    cluster_count = grid.points.size();
  } else if (distinct.normals.size() <= static_cast<size_t>(options.clusters)) {
    cluster_of_distinct.resize(distinct.normals.size());
    for (size_t i = 0; i < distinct.normals.size(); ++i) cluster_of_distinct[i] = static_cast<int32_t>(i);
    cluster_count = distinct.normals.size();
  } else {
    std::vector<Vec3> centers = SeedCenters(distinct, options.clusters, options.seed);
    SP_ASSIGN_OR_RETURN(cluster_of_distinct, SphericalKMeans(distinct, centers, options.max_iterations,
                                                             options.accelerate, stop, &image.iterations));
    cluster_count = centers.size();
  }
  // Renumber non-empty clusters in order of first appearance among samples; the representative
  // normal is the weighted mean of the members (the first member's normal if they cancel out).
  std::vector<int32_t> renumber(cluster_count, -1);
  std::vector<Vec3> sums;
  std::vector<Vec3> first_normal;
  image.sample_cluster.resize(normals.size());
  for (size_t s = 0; s < normals.size(); ++s) {
    const int32_t raw = cluster_of_distinct[distinct.of_sample[s]];
    if (renumber[raw] < 0) {
      renumber[raw] = static_cast<int32_t>(sums.size());
      sums.emplace_back();
      first_normal.push_back(normals[s]);
      image.weights.push_back(0.0);
    }
    const int32_t c = renumber[raw];
    image.sample_cluster[s] = c;
    sums[c] += weights[s] * normals[s];
    image.weights[c] += weights[s];
  }
  image.normals.resize(sums.size());
  for (size_t c = 0; c < sums.size(); ++c) {
    const double len = Norm(sums[c]);
    image.normals[c] = len > 1e-300 ? sums[c] / len : first_normal[c];
  }
  return image;
}

}  // namespace sp
