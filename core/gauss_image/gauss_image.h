// Weighted Gaussian image (Tang & Liu 2005, §3.1, Definition 1, and §5.1): the samples' unit
// normals clustered into m representative normals whose weights are the samples' summed area.
// Used by the plan stage between sampling and the duals.
#ifndef SETUP_PLANNER_CORE_GAUSS_IMAGE_GAUSS_IMAGE_H_
#define SETUP_PLANNER_CORE_GAUSS_IMAGE_GAUSS_IMAGE_H_

#include <cstdint>
#include <vector>

#include "absl/status/statusor.h"
#include "core/common/stop_token.h"
#include "core/common/vec3.h"

namespace sp {

enum class GaussImageMethod {
  kSphericalKMeans,  // the paper's choice: k-means on the sphere with k-means++ seeding
  kGeodesicGrid,     // deterministic binning on the cells of a subdivided icosahedron
};

struct GaussImageOptions {
  GaussImageMethod method = GaussImageMethod::kSphericalKMeans;
  int clusters = 256;       // m wanted; the result may have fewer (fewer distinct normals)
  uint64_t seed = 1;        // k-means++ seeding
  int max_iterations = 30;  // k-means rounds; stops earlier when no sample changes cluster
  bool accelerate = true;   // Hamerly's bounds; false = plain Lloyd (the tests' reference)
};

struct GaussImage {
  std::vector<Vec3> normals;            // m unit representative normals (weighted mean of members)
  std::vector<double> weights;          // m summed sample weights (areas)
  std::vector<int32_t> sample_cluster;  // #samples: the cluster of each sample
  int iterations = 0;                   // k-means rounds run (0 for the grid)
};

// `normals` (#S unit vectors) and `weights` (#S, >= 0) of the samples. InvalidArgument when the sizes
// differ, a normal is not unit length (|n| - 1 > 1e-6), a weight is negative or not finite, or
// options.clusters < 1. An empty input gives an empty image. Deterministic for a given seed.
absl::StatusOr<GaussImage> BuildGaussImage(const std::vector<Vec3>& normals, const std::vector<double>& weights,
                                           const GaussImageOptions& options, const StopToken& stop = {});

// Vertices of the icosahedron subdivided `level` times and pushed onto the sphere
// (10 * 4^level + 2 points); exposed for tests and for direction sets.
std::vector<Vec3> GeodesicGridPoints(int level);

}  // namespace sp

#endif  // SETUP_PLANNER_CORE_GAUSS_IMAGE_GAUSS_IMAGE_H_
