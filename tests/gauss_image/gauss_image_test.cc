// Weighted Gaussian image: both methods against direct computations.
#include "core/gauss_image/gauss_image.h"

#include <cmath>
#include <numeric>
#include <random>

#include "core/mesh/part_generators.h"
#include "gtest/gtest.h"

namespace sp {
namespace {

std::vector<Vec3> RandomUnitVectors(int n, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g;
  std::vector<Vec3> out;
  while (static_cast<int>(out.size()) < n) {
    const Vec3 v{g(rng), g(rng), g(rng)};
    if (Norm(v) > 1e-3) out.push_back(Normalized(v));
  }
  return out;
}

void FaceNormalsAndAreas(const TriangleMesh& mesh, std::vector<Vec3>* normals, std::vector<double>* areas) {
  for (int32_t f = 0; f < static_cast<int32_t>(mesh.faces.size()); ++f) {
    normals->push_back(FaceNormal(mesh, f));
    areas->push_back(FaceArea(mesh, f));
  }
}

class BothMethods : public ::testing::TestWithParam<GaussImageMethod> {};

TEST_P(BothMethods, BoxGivesItsSixFaceNormalsWeightedByArea) {
  auto box = MakePart("box", {.resolution = 2});
  ASSERT_TRUE(box.ok());
  std::vector<Vec3> normals;
  std::vector<double> areas;
  FaceNormalsAndAreas(*box, &normals, &areas);
  GaussImageOptions options;
  options.method = GetParam();
  options.clusters = 200;
  auto image = BuildGaussImage(normals, areas, options);
  ASSERT_TRUE(image.ok()) << image.status();
  ASSERT_EQ(image->normals.size(), 6u);
  for (size_t c = 0; c < 6; ++c) {
    const Vec3 n = image->normals[c];
    const double expected = std::abs(n.x) > 0.5 ? 30 * 20 : std::abs(n.y) > 0.5 ? 40 * 20 : 40 * 30;
    EXPECT_NEAR(image->weights[c], expected, 1e-9);
    EXPECT_NEAR(std::max({std::abs(n.x), std::abs(n.y), std::abs(n.z)}), 1.0, 1e-12);
  }
}

TEST_P(BothMethods, WeightsAreConservedAndEverySampleHasACluster) {
  const auto normals = RandomUnitVectors(5000, 7);
  std::vector<double> weights(normals.size());
  for (size_t i = 0; i < weights.size(); ++i) weights[i] = 0.5 + (i % 7);
  GaussImageOptions options;
  options.method = GetParam();
  options.clusters = 160;
  auto image = BuildGaussImage(normals, weights, options);
  ASSERT_TRUE(image.ok()) << image.status();
  EXPECT_GT(image->normals.size(), 100u);
  EXPECT_LE(image->normals.size(), 200u);
  EXPECT_NEAR(std::accumulate(image->weights.begin(), image->weights.end(), 0.0),
              std::accumulate(weights.begin(), weights.end(), 0.0), 1e-6);
  std::vector<double> recomputed(image->normals.size(), 0.0);
  std::vector<Vec3> sums(image->normals.size());
  for (size_t s = 0; s < normals.size(); ++s) {
    const int32_t c = image->sample_cluster[s];
    ASSERT_GE(c, 0);
    ASSERT_LT(c, static_cast<int32_t>(image->normals.size()));
    recomputed[c] += weights[s];
    sums[c] += weights[s] * normals[s];
  }
  for (size_t c = 0; c < sums.size(); ++c) {
    EXPECT_NEAR(recomputed[c], image->weights[c], 1e-9);
    EXPECT_NEAR(Dot(Normalized(sums[c]), image->normals[c]), 1.0, 1e-12);  // weighted mean
  }
}

TEST_P(BothMethods, SameSeedGivesTheSameImage) {
  const auto normals = RandomUnitVectors(3000, 11);
  const std::vector<double> weights(normals.size(), 1.0);
  GaussImageOptions options;
  options.method = GetParam();
  options.clusters = 64;
  options.seed = 5;
  auto a = BuildGaussImage(normals, weights, options);
  auto b = BuildGaussImage(normals, weights, options);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_EQ(a->sample_cluster, b->sample_cluster);
  ASSERT_EQ(a->normals.size(), b->normals.size());
  for (size_t c = 0; c < a->normals.size(); ++c) EXPECT_EQ(a->normals[c], b->normals[c]);
}

INSTANTIATE_TEST_SUITE_P(Methods, BothMethods,
                         ::testing::Values(GaussImageMethod::kSphericalKMeans, GaussImageMethod::kGeodesicGrid),
                         [](const auto& info) {
                           return info.param == GaussImageMethod::kSphericalKMeans ? std::string("KMeans")
                                                                                   : std::string("Grid");
                         });

TEST(SphericalKMeans, HamerlyBoundsGiveExactlyThePlainLloydResult) {
  for (uint64_t seed : {1, 2, 3}) {
    const auto normals = RandomUnitVectors(4000, 100 + seed);
    std::vector<double> weights(normals.size());
    for (size_t i = 0; i < weights.size(); ++i) weights[i] = 1.0 + std::sin(static_cast<double>(i));
    GaussImageOptions fast;
    fast.clusters = 50;
    fast.seed = seed;
    fast.max_iterations = 100;
    GaussImageOptions plain = fast;
    plain.accelerate = false;
    auto a = BuildGaussImage(normals, weights, fast);
    auto b = BuildGaussImage(normals, weights, plain);
    ASSERT_TRUE(a.ok() && b.ok());
    EXPECT_EQ(a->sample_cluster, b->sample_cluster) << "seed " << seed;
    EXPECT_EQ(a->iterations, b->iterations);
  }
}

TEST(SphericalKMeans, ConvergedClustersAreNearestCentreCells) {
  const auto normals = RandomUnitVectors(3000, 42);
  const std::vector<double> weights(normals.size(), 1.0);
  GaussImageOptions options;
  options.clusters = 40;
  options.max_iterations = 500;
  auto image = BuildGaussImage(normals, weights, options);
  ASSERT_TRUE(image.ok());
  ASSERT_LT(image->iterations, 500);  // converged
  for (size_t s = 0; s < normals.size(); ++s) {
    const double own = Dot(normals[s], image->normals[image->sample_cluster[s]]);
    for (const Vec3& c : image->normals) EXPECT_LE(Dot(normals[s], c), own + 1e-12);
  }
}

TEST(GeodesicGrid, SampleGoesToTheNearestGridPointLikeBruteForce) {
  const auto normals = RandomUnitVectors(4000, 9);
  const std::vector<double> weights(normals.size(), 1.0);
  GaussImageOptions options;
  options.method = GaussImageMethod::kGeodesicGrid;
  options.clusters = 642;
  auto image = BuildGaussImage(normals, weights, options);
  ASSERT_TRUE(image.ok());
  const auto grid = GeodesicGridPoints(3);
  ASSERT_EQ(grid.size(), 642u);
  // Samples in one cluster share one nearest grid point, and different clusters different ones.
  std::vector<int32_t> grid_of_cluster(image->normals.size(), -1);
  for (size_t s = 0; s < normals.size(); ++s) {
    int32_t best = 0;
    for (int32_t g = 1; g < 642; ++g) {
      if (Dot(grid[g], normals[s]) > Dot(grid[best], normals[s])) best = g;
    }
    int32_t& slot = grid_of_cluster[image->sample_cluster[s]];
    if (slot < 0) slot = best;
    EXPECT_EQ(slot, best) << "sample " << s;
  }
  std::sort(grid_of_cluster.begin(), grid_of_cluster.end());
  EXPECT_EQ(std::adjacent_find(grid_of_cluster.begin(), grid_of_cluster.end()), grid_of_cluster.end());
}

TEST(GaussImage, BadInputIsRejected) {
  EXPECT_FALSE(BuildGaussImage({{0, 0, 1}}, {1, 2}, {}).ok());
  EXPECT_FALSE(BuildGaussImage({{0, 0, 2}}, {1}, {}).ok());
  EXPECT_FALSE(BuildGaussImage({{0, 0, 1}}, {-1}, {}).ok());
  EXPECT_FALSE(BuildGaussImage({{0, 0, 1}}, {1}, {.clusters = 0}).ok());
  auto empty = BuildGaussImage({}, {}, {});
  ASSERT_TRUE(empty.ok());
  EXPECT_TRUE(empty->normals.empty());
}

TEST(GaussImage, SphereClustersHaveComparableWeights) {
  auto sphere = MakePart("sphere", {.resolution = 4});
  ASSERT_TRUE(sphere.ok());
  std::vector<Vec3> normals;
  std::vector<double> areas;
  FaceNormalsAndAreas(*sphere, &normals, &areas);
  auto image = BuildGaussImage(normals, areas, {.clusters = 100});
  ASSERT_TRUE(image.ok());
  ASSERT_EQ(image->normals.size(), 100u);
  const double mean = std::accumulate(image->weights.begin(), image->weights.end(), 0.0) / 100;
  for (double w : image->weights) {
    EXPECT_GT(w, 0.3 * mean);
    EXPECT_LT(w, 3.0 * mean);
  }
}

}  // namespace
}  // namespace sp
