#include "core/mhp/duplicate_normals.h"

#include <algorithm>
#include <numeric>

#include "core/spherical/exact_predicates.h"

namespace sp {

MergedNormals MergeDuplicateNormals(const std::vector<Vec3>& normals, const std::vector<double>& weights,
                                    const std::vector<SphericalPolygon>& duals) {
  MergedNormals out;
  out.entry.assign(normals.size(), -1);
  std::vector<size_t> order(normals.size());
  std::iota(order.begin(), order.end(), size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return weights[a] > weights[b]; });
  MhpInstance& instance = out.instance;
  std::vector<Vec3> units;  // normalised instance normals, as the solvers compare them
  for (size_t c : order) {
    const Vec3 unit = Normalized(normals[c]);
    size_t same = units.size();
    for (size_t i = 0; i < units.size() && same == units.size(); ++i) {
      if (SameDirection(units[i], unit)) same = i;
    }
    if (same == units.size()) {
      out.entry[c] = static_cast<int32_t>(units.size());
      units.push_back(unit);
      instance.normals.push_back(normals[c]);
      instance.weights.push_back(weights[c]);
      instance.duals.push_back(duals[c]);
      continue;
    }
    SphericalPolygon merged = instance.duals[same].Intersect(duals[c]);
    if (merged.IsEmpty()) continue;
    instance.duals[same] = std::move(merged);
    instance.weights[same] += weights[c];
    out.entry[c] = static_cast<int32_t>(same);
  }
  return out;
}

}  // namespace sp
