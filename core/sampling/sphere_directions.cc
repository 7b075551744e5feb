#include "core/sampling/sphere_directions.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "core/common/angles.h"

namespace sp {

std::vector<Vec3> SphereDirections(int count) {
  std::vector<Vec3> out;
  if (count <= 0) return out;
  out.reserve(count);
  // Golden angle pi (3 - sqrt 5): successive points never line up, so the lattice has no
  // preferred meridian.
  const double golden = kPi * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < count; ++i) {
    const double z = 1.0 - (2.0 * i + 1.0) / count;
    const double rho = std::sqrt(std::max(0.0, 1.0 - z * z));
    const double phi = golden * i;
    out.push_back(Normalized(Vec3{rho * std::cos(phi), rho * std::sin(phi), z}));
  }
  return out;
}

std::vector<std::vector<int>> NearestDirections(const std::vector<Vec3>& directions, int k) {
  const int n = static_cast<int>(directions.size());
  k = std::max(0, std::min(k, n - 1));
  std::vector<std::vector<int>> out(n);
  std::vector<std::pair<double, int>> scored;
  for (int i = 0; i < n; ++i) {
    scored.clear();
    for (int j = 0; j < n; ++j) {
      if (j != i) scored.emplace_back(-Dot(directions[i], directions[j]), j);
    }
    std::partial_sort(scored.begin(), scored.begin() + k, scored.end());
    for (int m = 0; m < k; ++m) out[i].push_back(scored[m].second);
  }
  return out;
}

}  // namespace sp
