// Every parametric part is a closed outward 2-manifold with the volume its dimensions give.
#include "core/mesh/part_generators.h"

#include <cmath>

#include "core/common/angles.h"
#include "core/mesh/mesh_report.h"
#include "gtest/gtest.h"

namespace sp {
namespace {

struct PartCase {
  const char* name;
  double volume;
  double relative_tolerance;  // exact for voxel parts, discretisation error for curved ones
};

class PartGenerators : public ::testing::TestWithParam<PartCase> {};

TEST_P(PartGenerators, PartIsClosedOutwardAndHasItsVolume) {
  const PartCase& c = GetParam();
  for (int res : {1, 2}) {
    auto part = MakePart(c.name, {.resolution = res});
    ASSERT_TRUE(part.ok()) << part.status();
    TriangleMesh mesh = *part;
    const MeshReport r = AnalyzeAndOrient(mesh, {.repair = false});
    EXPECT_TRUE(r.closed) << c.name;
    EXPECT_EQ(r.inconsistent_edges, 0) << c.name;
    EXPECT_EQ(r.connected_components, 1) << c.name;
    EXPECT_TRUE(r.degenerate_faces.empty()) << c.name;
    EXPECT_TRUE(r.duplicate_faces.empty()) << c.name;
    EXPECT_NEAR(r.signed_volume, c.volume, c.volume * c.relative_tolerance) << c.name << " res " << res;
  }
}

INSTANTIATE_TEST_SUITE_P(
    AllParts, PartGenerators,
    ::testing::Values(PartCase{"box", 40 * 30 * 20, 1e-12}, PartCase{"pocket_box", 60 * 40 * 30 - 30 * 20 * 15, 1e-12},
                      PartCase{"slot", 60 * 40 * 30 - 4 * 40 * 15, 1e-12},
                      PartCase{"overhang", 60 * 40 * 10 + 10 * 40 * 20 + 60 * 40 * 10, 1e-12},
                      PartCase{"pocket_hole", 60 * 40 * 30 - 20 * 20 * 12 - 14 * 14 * 20, 1e-12},
                      PartCase{"double_pocket", 60 * 40 * 20 - 2 * 30 * 20 * 8, 1e-12},
                      // cylinder minus spherical cap of height 15 of a radius-25 sphere
                      PartCase{"bowl", kPi * 30 * 30 * 20 - kPi * 15 * 15 * (3 * 25 - 15) / 3, 0.05},
                      PartCase{"sphere", 4.0 / 3.0 * kPi * 20 * 20 * 20, 0.05},
                      PartCase{"torus", 2 * kPi* kPi * 20 * 8 * 8, 0.08}),
    [](const ::testing::TestParamInfo<PartCase>& info) { return std::string(info.param.name); });

TEST(PartGenerators, UnknownPartAndBadOptionsAreRejected) {
  EXPECT_FALSE(MakePart("teapot").ok());
  EXPECT_FALSE(MakePart("box", {.resolution = 0}).ok());
  EXPECT_FALSE(MakePart("sphere", {.resolution = 8}).ok());
  EXPECT_FALSE(MakePart("torus", {.resolution = 49}).ok());
  EXPECT_FALSE(MakePart("box", {.resolution = 33}).ok());
  EXPECT_FALSE(MakePart("slot", {.resolution = 1, .slot_width = 50}).ok());
}

// The openings' walls are present: block or plate area plus four walls per pocket or hole.
TEST(PartGenerators, KnownAnswerPartsHaveTheirOpeningWalls) {
  for (int res : {1, 3}) {
    auto hole = MakePart("pocket_hole", {.resolution = res});
    ASSERT_TRUE(hole.ok());
    EXPECT_NEAR(AnalyzeAndOrient(*hole).surface_area, 10800 + 4 * 20 * 12 + 4 * 14 * 20, 1e-9);
    auto plate = MakePart("double_pocket", {.resolution = res});
    ASSERT_TRUE(plate.ok());
    EXPECT_NEAR(AnalyzeAndOrient(*plate).surface_area, 8800 + 2 * 2 * (30 + 20) * 8, 1e-9);
  }
}

TEST(PartGenerators, SlotWidthChangesTheVolume) {
  auto part = MakePart("slot", {.resolution = 1, .slot_width = 10});
  ASSERT_TRUE(part.ok());
  EXPECT_NEAR(AnalyzeAndOrient(*part).signed_volume, 72000 - 10 * 40 * 15, 1e-9);
}

}  // namespace
}  // namespace sp
