// The plan pipeline on parts with known answers, and its invariants on every generated part.
#include "core/plan/plan_setups.h"

#include <png.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "core/mesh/mesh_reader.h"
#include "core/render/plan_render.h"
#include "core/sampling/sphere_directions.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/plan/plan_test_util.h"

namespace sp {
namespace {

using testing::ExpectConsistentPlan;
using testing::MustPlan;
using testing::PartMesh;
using testing::Tool;

struct PartCase {
  const char* part;
  double radius;
};

class EveryPart : public ::testing::TestWithParam<PartCase> {};

TEST_P(EveryPart, PlanIsConsistentAndDeterministic) {
  const LoadedMesh mesh = PartMesh(GetParam().part);
  const PlanOptions options = Tool(GetParam().radius);
  const SetupPlan a = MustPlan(mesh, options);
  ExpectConsistentPlan(mesh, options, a);
  const SetupPlan b = MustPlan(mesh, options);
  EXPECT_EQ(a.face_setup, b.face_setup);
  ASSERT_EQ(a.setups.size(), b.setups.size());
  for (size_t k = 0; k < a.setups.size(); ++k) EXPECT_EQ(a.setups[k].direction, b.setups[k].direction);
  EXPECT_EQ(a.objective, b.objective);
}

INSTANTIATE_TEST_SUITE_P(Parts, EveryPart,
                         ::testing::Values(PartCase{"box", 1}, PartCase{"pocket_box", 2}, PartCase{"slot", 1},
                                           PartCase{"bowl", 2}, PartCase{"overhang", 1}, PartCase{"sphere", 1},
                                           PartCase{"torus", 0.5}, PartCase{"box", 0}),
                         [](const auto& info) {
                           return std::string(info.param.part) + "_r" +
                                  std::to_string(static_cast<int>(info.param.radius * 10));
                         });

struct ExampleCase {
  const char* file;
  double radius;
};

class EveryExamplePart : public ::testing::TestWithParam<ExampleCase> {};

// The real parts in examples/ (CAD exports that close with a 1e-6 weld).
TEST_P(EveryExamplePart, PlanIsConsistentAndDeterministic) {
  LoadOptions load;
  load.weld.relative_tolerance = 1e-6;
  auto mesh = LoadMeshFile(std::string(SP_SOURCE_DIR) + "/examples/" + GetParam().file, load);
  ASSERT_TRUE(mesh.ok()) << mesh.status();
  const PlanOptions options = Tool(GetParam().radius);
  const SetupPlan a = MustPlan(*mesh, options);
  ExpectConsistentPlan(*mesh, options, a);
  EXPECT_GT(a.coverage, 0.5);
  const SetupPlan b = MustPlan(*mesh, options);
  EXPECT_EQ(a.face_setup, b.face_setup);
  EXPECT_EQ(a.served_quality, b.served_quality);
}

INSTANTIATE_TEST_SUITE_P(Examples, EveryExamplePart,
                         ::testing::Values(ExampleCase{"block_featuretype.stl", 0.05},
                                           ExampleCase{"bracket_idler_riser.stl", 0.03},
                                           ExampleCase{"fandisk.obj", 0.02}, ExampleCase{"torus.stl", 0.05}),
                         [](const auto& info) {
                           std::string name = info.param.file;
                           return name.substr(0, name.find('.'));
                         });

TEST(PlanSetups, ConvexSphereIsCoveredBySplittingIntoHemispheres) {
  const LoadedMesh mesh = PartMesh("sphere", 2);
  const SetupPlan plan = MustPlan(mesh, Tool(1));
  EXPECT_GE(plan.coverage, 0.999);
  ASSERT_EQ(plan.setups.size(), 2u);
  // Hemisphere-like: the two directions are (nearly) opposite and serve half the area each.
  EXPECT_LT(Dot(plan.setups[0].direction, plan.setups[1].direction), -0.99);
  EXPECT_NEAR(plan.setups[0].area / plan.total_area, 0.5, 0.05);
  // E / W -> 1/2 for a finely sampled sphere (the mean of cos over a hemisphere).
  EXPECT_NEAR(plan.objective / plan.total_area, 0.5, 0.02);
}

TEST(PlanSetups, BoxIsFullyCoveredAndSplitIntoOppositeCorners) {
  const LoadedMesh mesh = PartMesh("box", 1);
  const SetupPlan plan = MustPlan(mesh, Tool(1));
  EXPECT_DOUBLE_EQ(plan.coverage, 1.0);
  // Each side takes three mutually orthogonal faces: E = 2 |(600, 800, 1200)|.
  EXPECT_NEAR(plan.objective, 2 * std::sqrt(600.0 * 600 + 800 * 800 + 1200 * 1200), 1e-6);
}

TEST(PlanSetups, SlotNarrowerThanTheToolLeavesItsFloorUnreachableAndAWiderOneDoesNot) {
  // Slot width 4 at x in [28, 32], floor at z = 15; a ball of radius 3 (diameter 6) cannot enter.
  const LoadedMesh mesh = PartMesh("slot", 1, 4.0);
  const SetupPlan narrow = MustPlan(mesh, Tool(3));
  const SetupPlan wide = MustPlan(mesh, Tool(1));
  int floor_faces = 0;
  for (int32_t f = 0; f < static_cast<int32_t>(mesh.mesh.faces.size()); ++f) {
    const Vec3 c = FaceCentroid(mesh.mesh, f), n = FaceNormal(mesh.mesh, f);
    if (!(n.z > 0.99 && std::abs(c.z - 15) < 1e-9 && c.x > 28 && c.x < 32)) continue;
    ++floor_faces;
    EXPECT_EQ(narrow.face_setup[f], kUnassignedFace) << "face " << f;
    EXPECT_THAT(narrow.unreachable_faces, ::testing::Contains(f));
    // With r = 1 the floor is reachable (only from near +Z, which two setups need not include).
    EXPECT_THAT(wide.unreachable_faces, ::testing::Not(::testing::Contains(f)));
  }
  EXPECT_GT(floor_faces, 0);
}

TEST(PlanSetups, OverhangHidesTheBaseFromPlusZ) {
  const LoadedMesh mesh = PartMesh("overhang", 1);
  const PlanOptions options = Tool(1);
  const SetupPlan plan = MustPlan(mesh, options);
  auto oracle = AccessibilityOracle::Build(mesh.mesh, options.tool);
  ASSERT_TRUE(oracle.ok());
  int under = 0;
  for (int32_t f = 0; f < static_cast<int32_t>(mesh.mesh.faces.size()); ++f) {
    const Vec3 c = FaceCentroid(mesh.mesh, f), n = FaceNormal(mesh.mesh, f);
    if (!(n.z > 0.99 && std::abs(c.z - 10) < 1e-9 && c.x > 12)) continue;
    ++under;
    EXPECT_FALSE((*oracle)->Accessible(c, n, {0, 0, 1}));
    const int32_t s = plan.face_setup[f];
    if (s >= 0) {
      EXPECT_LT(plan.setups[s].direction.z, 0.999) << "face " << f;
    }
  }
  EXPECT_GT(under, 0);
}

TEST(PlanSetups, BowlCavityIsReachedFromAbove) {
  const LoadedMesh mesh = PartMesh("bowl", 1);
  const SetupPlan plan = MustPlan(mesh, Tool(2));
  double cavity = 0, served = 0;
  for (int32_t f = 0; f < static_cast<int32_t>(mesh.mesh.faces.size()); ++f) {
    const Vec3 c = FaceCentroid(mesh.mesh, f);
    if (std::hypot(c.x, c.y) > 20 || c.z < 4 || c.z > 19.9) continue;  // the spherical cavity
    cavity += FaceArea(mesh.mesh, f);
    if (plan.face_setup[f] >= 0) served += FaceArea(mesh.mesh, f);
  }
  EXPECT_GT(cavity, 0);
  EXPECT_GE(served / cavity, 0.99);
}

TEST(PlanSetups, TorusOuterSurfaceIsCoveredByTheTwoSetups) {
  const LoadedMesh mesh = PartMesh("torus", 1);
  const SetupPlan plan = MustPlan(mesh, Tool(0.5));
  int outer = 0;
  for (int32_t f = 0; f < static_cast<int32_t>(mesh.mesh.faces.size()); ++f) {
    const Vec3 c = FaceCentroid(mesh.mesh, f);
    if (std::hypot(c.x, c.y) < 20 + 1e-9) continue;  // outside the tube's centre circle
    ++outer;
    EXPECT_GE(plan.face_setup[f], 0) << "face " << f;
  }
  EXPECT_GT(outer, 0);
}

TEST(PlanSetups, MoreSetupsNeverServeLess) {
  const LoadedMesh mesh = PartMesh("overhang", 1);
  PlanOptions options = Tool(1);
  double previous_coverage = 0;
  for (int k : {1, 2, 3, 4, 5}) {
    options.setups = k;
    const SetupPlan plan = MustPlan(mesh, options);
    ExpectConsistentPlan(mesh, options, plan);
    EXPECT_GE(plan.coverage + 1e-12, previous_coverage) << k << " setups";
    previous_coverage = plan.coverage;
  }
  // The C-shape needs +Z, -Z, the opening and tilted views of its side walls.
  EXPECT_DOUBLE_EQ(previous_coverage, 1.0);
}

TEST(PlanSetups, StepoverGivesScallopHeights) {
  const LoadedMesh mesh = PartMesh("sphere", 1);
  PlanOptions options = Tool(2);
  options.stepover = 0.5;
  const SetupPlan plan = MustPlan(mesh, options);
  ASSERT_EQ(plan.face_scallop_height.size(), mesh.mesh.faces.size());
  for (size_t k = 0; k < plan.setups.size(); ++k) {
    double max_h = 0;
    for (size_t f = 0; f < plan.face_setup.size(); ++f) {
      if (plan.face_setup[f] == static_cast<int32_t>(k)) max_h = std::max(max_h, plan.face_scallop_height[f]);
    }
    EXPECT_DOUBLE_EQ(plan.setups[k].max_scallop_height, max_h);
    EXPECT_GT(max_h, 2 - std::sqrt(4 - 0.0625));  // at least the head-on value
  }
}

TEST(PlanSetups, BadOptionsAreRejectedNamingTheField) {
  const LoadedMesh mesh = PartMesh("box", 1);
  struct Bad {
    PlanOptions options;
    const char* field;
  };
  std::vector<Bad> cases;
  auto add = [&](auto edit, const char* field) {
    PlanOptions o = Tool(1);
    edit(o);
    cases.push_back({o, field});
  };
  add([](PlanOptions& o) { o.tool.radius = -1; }, "tool.radius");
  add([](PlanOptions& o) { o.tool.radius = std::nan(""); }, "tool.radius");
  add([](PlanOptions& o) { o.tool.radius = 1e9; }, "tool.radius");
  add([](PlanOptions& o) { o.tool.length = -2; }, "tool.length");
  add([](PlanOptions& o) { o.tool.holder_radius = 5; }, "tool.holder_radius");
  add([](PlanOptions& o) { o.setups = 0; }, "setups");
  add([](PlanOptions& o) { o.setups = 99; }, "setups");
  add([](PlanOptions& o) { o.clusters = -1; }, "clusters");
  add([](PlanOptions& o) { o.directions = 3; }, "directions");
  add([](PlanOptions& o) { o.samples = -5; }, "samples");
  add([](PlanOptions& o) { o.stepover = -1; }, "stepover");
  add(
      [](PlanOptions& o) {
        o.tool.radius = 0;
        o.stepover = 1;
      },
      "stepover");
  for (const Bad& c : cases) {
    auto plan = PlanSetups(mesh, c.options);
    ASSERT_FALSE(plan.ok()) << c.field;
    EXPECT_EQ(plan.status().code(), absl::StatusCode::kInvalidArgument);
    EXPECT_THAT(std::string(plan.status().message()), ::testing::StartsWith(c.field));
  }
}

TEST(PlanSetups, CancelledAndExpiredTokensStopThePlan) {
  const LoadedMesh mesh = PartMesh("torus", 2);
  StopToken cancelled;
  cancelled.RequestStop();
  EXPECT_EQ(PlanSetups(mesh, Tool(1), cancelled).status().code(), absl::StatusCode::kCancelled);
  StopToken expired;
  expired.SetDeadline(StopToken::Clock::now() - std::chrono::seconds(1));
  EXPECT_EQ(PlanSetups(mesh, Tool(1), expired).status().code(), absl::StatusCode::kDeadlineExceeded);
}

class RecordingProgress : public Progress {
 public:
  void Report(const std::string& stage, double fraction) override { events.push_back({stage, fraction}); }
  std::vector<std::pair<std::string, double>> events;
};

TEST(PlanSetups, ProgressReportsEveryStageInOrderEndingAtOne) {
  const LoadedMesh mesh = PartMesh("pocket_box", 1);
  RecordingProgress progress;
  ASSERT_TRUE(PlanSetups(mesh, Tool(1), {}, &progress).ok());
  ASSERT_FALSE(progress.events.empty());
  std::vector<std::string> stages;
  for (const auto& [stage, fraction] : progress.events) {
    EXPECT_GE(fraction, 0.0);
    EXPECT_LE(fraction, 1.0);
    if (stages.empty() || stages.back() != stage) stages.push_back(stage);
  }
  EXPECT_EQ(stages.front(), "sample");
  EXPECT_EQ(stages.back(), "report");
  EXPECT_EQ(progress.events.back().second, 1.0);
}

// The plan against the best pair of a few hundred candidate directions and the part's axes, each
// pair scored exactly on every face (the test-only exhaustive reference): coverage within
// kCoverageTolerance of the best pair, and Q at least 0.99 of the best pair covering as much as
// the plan. Prints the figures for the docs.
TEST(PlanSetups, CoverageAndQualityAreCloseToTheBestCandidatePair) {
  std::vector<Vec3> candidates = SphereDirections(300);
  for (const Vec3& a : std::vector<Vec3>{{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}}) {
    candidates.push_back(a);
  }
  for (const auto& [part, radius] : std::vector<std::pair<const char*, double>>{
           {"box", 1}, {"pocket_box", 2}, {"slot", 1}, {"overhang", 1}, {"bowl", 2}}) {
    const LoadedMesh mesh = PartMesh(part, 1);
    const PlanOptions options = Tool(radius);
    const SetupPlan plan = MustPlan(mesh, options);
    auto oracle = AccessibilityOracle::Build(mesh.mesh, options.tool);
    ASSERT_TRUE(oracle.ok());
    const int32_t nf = static_cast<int32_t>(mesh.mesh.faces.size());
    std::vector<std::vector<double>> gain(candidates.size(), std::vector<double>(nf, -1));
    for (size_t k = 0; k < candidates.size(); ++k) {
      for (int32_t f = 0; f < nf; ++f) {
        const Vec3 c = FaceCentroid(mesh.mesh, f), n = FaceNormal(mesh.mesh, f);
        if (Dot(candidates[k], n) >= 0 && (*oracle)->Accessible(c, n, candidates[k])) {
          gain[k][f] = FaceArea(mesh.mesh, f) * Dot(candidates[k], n);
        }
      }
    }
    double best_covered = 0, best_covering = 0;
    size_t best_a = 0, best_b = 0;
    for (size_t a = 0; a < candidates.size(); ++a) {
      for (size_t b = a; b < candidates.size(); ++b) {
        double q = 0, covered = 0;
        for (int32_t f = 0; f < nf; ++f) {
          const double g = std::max(gain[a][f], gain[b][f]);
          if (g < 0) continue;
          q += g;
          covered += FaceArea(mesh.mesh, f);
        }
        best_covered = std::max(best_covered, covered);
        if (covered >= plan.assigned_area * (1 - 1e-9) && q > best_covering) {
          best_covering = q;
          best_a = a;
          best_b = b;
        }
      }
    }
    std::printf("[ best pair ] %-10s (%.3f, %.3f, %.3f) (%.3f, %.3f, %.3f)\n", part, candidates[best_a].x,
                candidates[best_a].y, candidates[best_a].z, candidates[best_b].x, candidates[best_b].y,
                candidates[best_b].z);
    const double ratio = best_covering > 0 ? plan.served_quality / best_covering : INFINITY;
    std::printf(
        "[ best pair ] %-10s plan coverage %.4f Q %.2f; best of %zu-direction pairs: coverage %.4f, "
        "Q covering as much %.2f, ratio %.3f\n",
        part, plan.coverage, plan.served_quality, candidates.size(), best_covered / plan.total_area, best_covering,
        ratio);
    EXPECT_GE(plan.assigned_area, best_covered - kCoverageTolerance * plan.total_area) << part;
    EXPECT_GE(ratio, 1 - kQualityTolerance) << part;
  }
}

// K = 3 is a recursion heuristic (docs/USAGE.md): compare its Q with the best triple of 120
// candidate directions, scored exactly on every face.
TEST(PlanSetups, ThreeSetupsComeCloseToTheBestCandidateTriple) {
  const std::vector<Vec3> candidates = SphereDirections(120);
  for (const auto& [part, radius] : std::vector<std::pair<const char*, double>>{{"overhang", 1}, {"pocket_box", 2}}) {
    const LoadedMesh mesh = PartMesh(part, 1);
    PlanOptions options = Tool(radius);
    options.setups = 3;
    const SetupPlan plan = MustPlan(mesh, options);
    ASSERT_EQ(plan.setups.size(), 3u);
    auto oracle = AccessibilityOracle::Build(mesh.mesh, options.tool);
    ASSERT_TRUE(oracle.ok());
    const int32_t nf = static_cast<int32_t>(mesh.mesh.faces.size());
    std::vector<std::vector<double>> gain(candidates.size(), std::vector<double>(nf, 0));
    for (size_t k = 0; k < candidates.size(); ++k) {
      for (int32_t f = 0; f < nf; ++f) {
        const Vec3 c = FaceCentroid(mesh.mesh, f), n = FaceNormal(mesh.mesh, f);
        if ((*oracle)->Accessible(c, n, candidates[k]))
          gain[k][f] = std::max(0.0, FaceArea(mesh.mesh, f) * Dot(candidates[k], n));
      }
    }
    double best = 0;
    std::vector<double> ab(nf);
    for (size_t a = 0; a < candidates.size(); ++a) {
      for (size_t b = a + 1; b < candidates.size(); ++b) {
        for (int32_t f = 0; f < nf; ++f) ab[f] = std::max(gain[a][f], gain[b][f]);
        for (size_t c = b + 1; c < candidates.size(); ++c) {
          double q = 0;
          for (int32_t f = 0; f < nf; ++f) q += std::max(ab[f], gain[c][f]);
          best = std::max(best, q);
        }
      }
    }
    const double ratio = plan.served_quality / best;
    std::printf("[ Q ratio K=3 ] %-10s plan Q %.2f (coverage %.3f), best of %zu-direction triples %.2f, ratio %.3f\n",
                part, plan.served_quality, plan.coverage, candidates.size(), best, ratio);
    EXPECT_GT(ratio, 0.85) << part;
  }
}

// The PNG as a viewer reads it: decoded with libpng, RGB, 8 bits per channel.
absl::StatusOr<Image> ReadPng(const std::string& path) {
  png_image png{};
  png.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&png, path.c_str())) return absl::InvalidArgumentError(png.message);
  png.format = PNG_FORMAT_RGB;
  Image image;
  image.width = static_cast<int>(png.width);
  image.height = static_cast<int>(png.height);
  image.rgb.resize(PNG_IMAGE_SIZE(png));
  if (!png_image_finish_read(&png, nullptr, image.rgb.data(), 0, nullptr)) {
    return absl::InvalidArgumentError(png.message);
  }
  return image;
}

// Whether `pixel` is `c` scaled by some factor in [0.15, 1] (the renderer's Lambert shading
// ranges over [0.35 * 0.55, 1]), up to the rounding of each channel.
bool IsShadeOf(const uint8_t* pixel, const Rgb& c) {
  const double cc = double(c[0]) * c[0] + double(c[1]) * c[1] + double(c[2]) * c[2];
  const double f = (pixel[0] * double(c[0]) + pixel[1] * double(c[1]) + pixel[2] * double(c[2])) / cc;
  if (f < 0.15 || f > 1.01) return false;
  for (int i = 0; i < 3; ++i) {
    if (std::fabs(pixel[i] - c[i] * f) > 2.0) return false;
  }
  return true;
}

// Face colours of a binary little-endian PLY whose faces carry uchar red, green, blue, read from
// the header's declared layout (not through the project's mesh reader, which drops colours).
struct PlyFaces {
  std::vector<std::array<int32_t, 3>> vertices;
  std::vector<Rgb> colors;
};
absl::StatusOr<PlyFaces> ReadPlyFaceColors(const std::string& path) {
  auto bytes = ReadFileBytes(path);
  if (!bytes.ok()) return bytes.status();
  const size_t header_end = bytes->find("end_header\n");
  if (header_end == std::string::npos) return absl::InvalidArgumentError("no end_header");
  std::istringstream header(bytes->substr(0, header_end));
  std::string line, element;
  int64_t vertices = 0, faces = 0, vertex_bytes = 0;
  std::vector<std::string> face_properties;
  bool little_endian = false;
  while (std::getline(header, line)) {
    std::istringstream words(line);
    std::string word, type;
    words >> word;
    if (word == "format") {
      words >> type;
      little_endian = type == "binary_little_endian";
    } else if (word == "element") {
      int64_t count = 0;
      words >> element >> count;
      (element == "vertex" ? vertices : faces) = count;
    } else if (word == "property" && element == "vertex") {
      words >> type;
      vertex_bytes += type == "double" ? 8 : 4;
    } else if (word == "property" && element == "face") {
      std::string rest;
      std::getline(words, rest);
      face_properties.push_back(rest);
    }
  }
  const std::vector<std::string> expected = {" list uchar int vertex_indices", " uchar red", " uchar green",
                                             " uchar blue"};
  if (!little_endian || face_properties != expected) return absl::InvalidArgumentError("unexpected PLY layout");
  size_t at = header_end + std::string("end_header\n").size() + static_cast<size_t>(vertices * vertex_bytes);
  PlyFaces out;
  for (int64_t f = 0; f < faces; ++f) {
    if (at + 16 > bytes->size() || (*bytes)[at] != 3) return absl::InvalidArgumentError("face record");
    std::array<int32_t, 3> v;
    std::memcpy(v.data(), bytes->data() + at + 1, 12);
    out.vertices.push_back(v);
    out.colors.push_back({static_cast<uint8_t>((*bytes)[at + 13]), static_cast<uint8_t>((*bytes)[at + 14]),
                          static_cast<uint8_t>((*bytes)[at + 15])});
    at += 16;
  }
  if (at != bytes->size()) return absl::InvalidArgumentError("trailing bytes");
  return out;
}

TEST(PlanRender, PlyAndPngShowEverySetupInItsColour) {
  const LoadedMesh mesh = PartMesh("pocket_box", 1);
  const SetupPlan plan = MustPlan(mesh, Tool(1));
  ASSERT_GE(plan.setups.size(), 2u);
  const RenderOptions options;
  auto image = RenderPlan(mesh.mesh, plan, options);
  ASSERT_TRUE(image.ok()) << image.status();
  EXPECT_EQ(image->width, 2 * options.panel_width);

  // The PNG decodes to exactly the rendered raster.
  const std::string png = std::string(SP_BINARY_DIR) + "/plan_render_test.png";
  ASSERT_TRUE(WritePng(png, *image).ok());
  auto decoded = ReadPng(png);
  ASSERT_TRUE(decoded.ok()) << decoded.status();
  ASSERT_EQ(decoded->width, image->width);
  ASSERT_EQ(decoded->height, image->height);
  EXPECT_TRUE(decoded->rgb == image->rgb);

  // Each view (one per setup direction, the first two setups) shows its setup's faces: many
  // pixels above the legend are shades of that setup's colour. The arrows and their labels are
  // drawn in exactly Shade(colour, 0.6) and are left out of the count, so the faces alone must
  // make it.
  for (int view = 0; view < 2; ++view) {
    const Rgb color = SetupColor(view);
    const Rgb arrow = {uint8_t(color[0] * 0.6), uint8_t(color[1] * 0.6), uint8_t(color[2] * 0.6)};
    int64_t shaded = 0;
    for (int y = 0; y < options.panel_height; ++y) {
      for (int x = view * options.panel_width; x < (view + 1) * options.panel_width; ++x) {
        const uint8_t* p = &decoded->rgb[3 * (static_cast<size_t>(y) * decoded->width + x)];
        if (p[0] == arrow[0] && p[1] == arrow[1] && p[2] == arrow[2]) continue;
        if (IsShadeOf(p, color)) ++shaded;
      }
    }
    std::printf("[ PNG ] view %d: %lld pixels of setup %d's colour\n", view + 1, static_cast<long long>(shaded),
                view + 1);
    EXPECT_GT(shaded, 2000) << "setup " << view + 1 << " is not visible in its view";
  }

  // The PLY carries every face, in order, coloured by the setup it was assigned to.
  const std::string ply = std::string(SP_BINARY_DIR) + "/plan_render_test.ply";
  ASSERT_TRUE(WritePlanPly(ply, mesh.mesh, plan).ok());
  auto faces = ReadPlyFaceColors(ply);
  ASSERT_TRUE(faces.ok()) << faces.status();
  ASSERT_EQ(faces->colors.size(), mesh.mesh.faces.size());
  std::set<int32_t> setups_seen;
  for (size_t f = 0; f < mesh.mesh.faces.size(); ++f) {
    EXPECT_EQ(faces->vertices[f], mesh.mesh.faces[f]) << "face " << f;
    ASSERT_EQ(faces->colors[f], SetupColor(plan.face_setup[f])) << "face " << f;
    setups_seen.insert(plan.face_setup[f]);
  }
  for (int32_t k = 0; k < static_cast<int32_t>(plan.setups.size()); ++k) {
    EXPECT_TRUE(setups_seen.count(k)) << "no face of setup " << k + 1 << " in the PLY";
  }
  auto reread = LoadMeshFile(ply);
  ASSERT_TRUE(reread.ok()) << reread.status();
  EXPECT_EQ(reread->mesh.faces.size(), mesh.mesh.faces.size());
}

}  // namespace
}  // namespace sp
