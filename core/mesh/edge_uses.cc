#include "core/mesh/edge_uses.h"

#include <algorithm>
#include <tuple>

namespace sp {

std::vector<EdgeUse> SortedEdgeUses(const TriangleMesh& mesh, const std::vector<bool>& include) {
  std::vector<EdgeUse> uses;
  uses.reserve(mesh.faces.size() * 3);
  for (size_t f = 0; f < mesh.faces.size(); ++f) {
    if (!include.empty() && !include[f]) continue;
    const Face& t = mesh.faces[f];
    for (int k = 0; k < 3; ++k) {
      const int32_t a = t[k], b = t[(k + 1) % 3];
      if (a == b) continue;
      uses.push_back({std::min(a, b), std::max(a, b), static_cast<int32_t>(f), a < b});
    }
  }
  std::sort(uses.begin(), uses.end(), [](const EdgeUse& x, const EdgeUse& y) {
    return std::tie(x.lo, x.hi, x.face) < std::tie(y.lo, y.hi, y.face);
  });
  return uses;
}

}  // namespace sp
