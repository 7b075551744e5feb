// STEP input: face numbering, orientation, welding, units, solid choice, shells and bad files.
#include "core/cad/step_reader.h"

#include <cmath>
#include <map>
#include <regex>
#include <set>
#include <string>

#include "core/cad/load_part.h"
#include "core/common/angles.h"
#include "core/common/field_error.h"
#include "core/mesh/mesh_reader.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/cad/cad_test_files.h"

namespace sp {
namespace {

using ::testing::HasSubstr;

double SignedVolume(const TriangleMesh& mesh) {
  double v = 0;
  for (const Face& f : mesh.faces) {
    v += Dot(mesh.vertices[f[0]], Cross(mesh.vertices[f[1]], mesh.vertices[f[2]])) / 6.0;
  }
  return v;
}

TEST(StepReader, LBracketIsOneClosedOutwardSolidWithItsStatedVolumeAndArea) {
  PartLoadOptions options = testing::InProcessStep();
  options.mesh.orient.repair = false;  // the reader's own winding must already be outward
  auto part = LoadPartFile(testing::StepPath("l_bracket_caxif.stp"), options);
  ASSERT_TRUE(part.ok()) << part.status();
  const PartSource& s = part->source;
  EXPECT_EQ(s.format, "step");
  EXPECT_EQ(s.topology, CadTopology::kSolid);
  EXPECT_EQ(s.face_count, 16);
  EXPECT_EQ(part->loaded.mesh.faces.size(), 1220u);  // tests/data/step/README.md, default options
  EXPECT_EQ(s.unit.name, "mm");
  EXPECT_EQ(s.unit.millimetres, 1.0);
  ASSERT_EQ(s.solids.size(), 1u);
  EXPECT_EQ(s.solids[0].faces, 16);
  EXPECT_TRUE(s.faces_without_triangles.empty());
  const MeshReport& r = part->loaded.report;
  // Shared edges and seams weld with no tolerance into one closed, consistently wound mesh.
  EXPECT_TRUE(r.closed);
  EXPECT_EQ(r.boundary_edges, 0);
  EXPECT_EQ(r.non_manifold_edges, 0);
  EXPECT_EQ(r.inconsistent_edges, 0);
  EXPECT_EQ(r.connected_components, 1);
  // The file states VOLUME_MEASURE(96858.549974) and AREA_MEASURE(24628.3256671); chords inside
  // curved faces lose a little of both (deflection 1e-3 x diagonal).
  EXPECT_NEAR(SignedVolume(part->loaded.mesh), 96858.549974, 0.005 * 96858.549974);
  EXPECT_NEAR(r.surface_area, 24628.3256671, 0.005 * 24628.3256671);
  // Every face has triangles, every label names one of the 16 faces.
  std::set<int32_t> seen(s.triangle_face.begin(), s.triangle_face.end());
  EXPECT_EQ(seen.size(), 16u);
  EXPECT_EQ(*seen.begin(), 0);
  EXPECT_EQ(*seen.rbegin(), 15);
  EXPECT_EQ(CadFaceName(11), "Face12");
}

TEST(StepReader, OrientationRepairHasNothingToDoOnTheCorpus) {
  for (const char* name : {"l_bracket_caxif.stp", "plate_caxif.stp"}) {
    auto part = LoadPartFile(testing::StepPath(name), testing::InProcessStep());
    ASSERT_TRUE(part.ok()) << part.status();
    EXPECT_EQ(part->loaded.report.faces_reoriented, 0) << name;
    EXPECT_FALSE(part->loaded.report.flipped_outward) << name;
    EXPECT_TRUE(part->loaded.report.closed) << name;
    EXPECT_GT(part->loaded.report.signed_volume, 0) << name;
  }
}

TEST(StepReader, PlateMatchesItsStatedVolumeAndArea) {
  auto part = LoadPartFile(testing::StepPath("plate_caxif.stp"), testing::InProcessStep());
  ASSERT_TRUE(part.ok()) << part.status();
  EXPECT_EQ(part->source.face_count, 18);
  EXPECT_EQ(part->loaded.mesh.faces.size(), 1716u);
  EXPECT_NEAR(part->loaded.report.signed_volume, 530575.245529, 0.005 * 530575.245529);
  EXPECT_NEAR(part->loaded.report.surface_area, 70027.4357372, 0.005 * 70027.4357372);
}

TEST(StepReader, FinerDeflectionGivesMoreTrianglesAndACloserArea) {
  PartLoadOptions coarse = testing::InProcessStep(), fine = testing::InProcessStep();
  coarse.step.deflection = 1.0;
  coarse.step.angular_deflection_deg = 30;
  fine.step.deflection = 0.01;
  fine.step.angular_deflection_deg = 5;
  auto a = LoadPartFile(testing::StepPath("l_bracket_caxif.stp"), coarse);
  auto b = LoadPartFile(testing::StepPath("l_bracket_caxif.stp"), fine);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_EQ(a->source.deflection, 1.0);
  EXPECT_NEAR(a->source.angular_deflection_rad, 30 * kDegToRad, 1e-15);
  EXPECT_LT(a->loaded.mesh.faces.size(), b->loaded.mesh.faces.size());
  EXPECT_LT(std::abs(b->loaded.report.surface_area - 24628.3256671),
            std::abs(a->loaded.report.surface_area - 24628.3256671));
  EXPECT_TRUE(b->loaded.report.closed);
  EXPECT_TRUE(a->loaded.report.closed);
}

TEST(StepReader, DefaultDeflectionIsRelativeToTheDiagonal) {
  auto part = LoadPartFile(testing::StepPath("l_bracket_caxif.stp"), testing::InProcessStep());
  ASSERT_TRUE(part.ok());
  const double diagonal = std::sqrt(50.0 * 50 + 60 * 60 + 100 * 100);
  EXPECT_NEAR(part->source.deflection, kDefaultRelativeDeflection * diagonal, 1e-6 * diagonal);
  EXPECT_NEAR(part->source.angular_deflection_rad, 0.2, 1e-12);
}

TEST(StepReader, LengthUnitIsReportedAndTheMeshStaysInFileUnits) {
  const std::string mm = testing::ReadStepText("l_bracket_caxif.stp");
  struct Case {
    std::string text, unit;
    double millimetres;
  };
  const Case cases[] = {
      {testing::WithInchUnit(mm), "inch", 25.4}, {testing::WithMetreUnit(mm), "m", 1000.0}, {mm, "mm", 1.0}};
  for (const Case& c : cases) {
    auto part = LoadPartBytes(c.text, MeshFormat::kStep, "bracket.stp", testing::InProcessStep());
    ASSERT_TRUE(part.ok()) << part.status();
    EXPECT_EQ(part->source.unit.name, c.unit);
    EXPECT_EQ(part->source.unit.millimetres, c.millimetres);
    // The file's numbers (50 x 60 x 100), whatever the unit.
    EXPECT_NEAR(part->loaded.report.bbox_max.x - part->loaded.report.bbox_min.x, 50.0, 1e-5) << c.unit;
    EXPECT_NEAR(part->loaded.report.bbox_max.y - part->loaded.report.bbox_min.y, 60.0, 1e-5) << c.unit;
    EXPECT_NEAR(part->loaded.report.bbox_max.z - part->loaded.report.bbox_min.z, 100.0, 1e-5) << c.unit;
    EXPECT_EQ(part->loaded.mesh.faces.size(), 1220u) << c.unit;
  }
}

TEST(StepReader, SeveralSolidsAreListedUnlessOneIsPickedOrAllArePlanned) {
  const std::string path = testing::StepPath("pr2_four_solids.stp");
  auto listed = LoadPartFile(path, testing::InProcessStep());
  ASSERT_FALSE(listed.ok());
  EXPECT_EQ(listed.status().code(), absl::StatusCode::kInvalidArgument);
  const std::string message(listed.status().message());
  EXPECT_THAT(message, HasSubstr(path));
  EXPECT_THAT(message, HasSubstr("4 solids"));
  EXPECT_THAT(message, HasSubstr("pick one with step.solid I or plan them together with step.all_solids:"));
  ASSERT_EQ(NamedFields(listed.status()).size(), 2u);
  int total_faces = 0;
  for (int i = 1; i <= 4; ++i) {
    std::smatch m;
    const std::regex line("solid " + std::to_string(i) + "( '[^']*')?: (\\d+) faces, bounding box \\(");
    ASSERT_TRUE(std::regex_search(message, m, line)) << message;
    total_faces += std::stoi(m[2]);
  }
  EXPECT_EQ(total_faces, 15);

  PartLoadOptions all = testing::InProcessStep();
  all.step.all_solids = true;
  auto together = LoadPartFile(path, all);
  ASSERT_TRUE(together.ok()) << together.status();
  EXPECT_EQ(together->source.topology, CadTopology::kSolids);
  EXPECT_EQ(together->source.face_count, 15);
  EXPECT_EQ(together->source.planned_solids, (std::vector<int32_t>{1, 2, 3, 4}));
  EXPECT_EQ(together->loaded.mesh.faces.size(), 11040u);

  int faces_one_by_one = 0;
  size_t triangles_one_by_one = 0;
  for (int i = 1; i <= 4; ++i) {
    PartLoadOptions one = testing::InProcessStep();
    one.step.solid = i;
    one.step.deflection = 1.0;  // coarse: this loop checks the choice, not the tessellation
    one.step.angular_deflection_deg = 30;
    auto solid = LoadPartFile(path, one);
    ASSERT_TRUE(solid.ok()) << solid.status();
    EXPECT_EQ(solid->source.topology, CadTopology::kSolid);
    EXPECT_EQ(solid->source.planned_solids, std::vector<int32_t>{i});
    EXPECT_EQ(solid->source.face_count, solid->source.solids[i - 1].faces);
    EXPECT_TRUE(solid->loaded.report.closed) << "solid " << i;
    // The mesh lies inside the listed bounding box.
    const BoundingBox& b = solid->source.solids[i - 1].bounds;
    const double slack = 1e-6 * b.Diagonal();
    EXPECT_GE(solid->loaded.report.bbox_min.x, b.min.x - slack);
    EXPECT_LE(solid->loaded.report.bbox_max.z, b.max.z + slack);
    faces_one_by_one += solid->source.face_count;
    triangles_one_by_one += solid->loaded.mesh.faces.size();
  }
  EXPECT_EQ(faces_one_by_one, 15);
  EXPECT_GT(triangles_one_by_one, 0u);

  PartLoadOptions too_far = testing::InProcessStep();
  too_far.step.solid = 5;
  auto bad = LoadPartFile(path, too_far);
  ASSERT_FALSE(bad.ok());
  // The core names the option by its own name and records where, for a front end to spell it.
  EXPECT_THAT(std::string(bad.status().message()), HasSubstr("step.solid 5: the file has"));
  const std::vector<NamedField> fields = NamedFields(bad.status());
  ASSERT_EQ(fields.size(), 1u);
  EXPECT_EQ(fields[0].name, "step.solid");
  EXPECT_EQ(bad.status().message().substr(fields[0].offset, 10), "step.solid");
}

TEST(StepReader, ShellWithoutSolidIsPlannedAsFacesAndSaysSo) {
  auto part = LoadPartBytes(testing::AsSurfaceModel(testing::ReadStepText("l_bracket_caxif.stp")), MeshFormat::kStep,
                            "shell.stp", testing::InProcessStep());
  ASSERT_TRUE(part.ok()) << part.status();
  EXPECT_EQ(part->source.topology, CadTopology::kFacesOnly);
  EXPECT_TRUE(part->source.solids.empty());
  EXPECT_EQ(part->source.face_count, 16);
  EXPECT_THAT(part->source.note, HasSubstr("no solid"));
  EXPECT_EQ(part->loaded.mesh.faces.size(), 1220u);
}

TEST(StepReader, BadFilesAreCleanErrorsNamingTheFile) {
  const std::string bracket = testing::ReadStepText("l_bracket_caxif.stp");
  const std::map<std::string, std::string> cases = {
      {"empty", ""},
      {"not_step", "solid cube\nendsolid cube\n"},
      {"header_only", "ISO-10303-21;\nHEADER;\nENDSEC;\nDATA;\nENDSEC;\nEND-ISO-10303-21;\n"},
      {"truncated", bracket.substr(0, bracket.size() / 2)},
      {"tessellated_only", testing::TessellatedOnlyStep()},
      {"binary", std::string("\x00\xff\x13ISO-10303-21;\x00\x01", 18)},
  };
  for (const auto& [name, text] : cases) {
    auto part = LoadPartBytes(text, MeshFormat::kStep, name + ".stp", testing::InProcessStep());
    if (part.ok()) {
      // A truncated file may still hold complete faces; then it must be a valid part.
      EXPECT_GT(part->loaded.mesh.faces.size(), 0u) << name;
      continue;
    }
    EXPECT_EQ(part.status().code(), absl::StatusCode::kInvalidArgument) << name << ": " << part.status();
    EXPECT_THAT(std::string(part.status().message()), HasSubstr(name + ".stp")) << name;
  }
}

// The option at fault is named (and recorded: core/common/field_error.h) by its StepOptions member.
std::vector<std::string> FieldNames(const absl::Status& status) {
  std::vector<std::string> out;
  for (const NamedField& f : NamedFields(status)) out.push_back(f.name);
  return out;
}

TEST(StepReader, OptionsOutOfRangeNameTheOption) {
  StepOptions o;
  o.deflection = -1;
  EXPECT_EQ(FieldNames(ValidateStepOptions(o)), std::vector<std::string>{"step.deflection"});
  o = {};
  o.angular_deflection_deg = 0.01;
  EXPECT_EQ(FieldNames(ValidateStepOptions(o)), std::vector<std::string>{"step.angular_deflection_deg"});
  o = {};
  o.solid = 1;
  o.all_solids = true;
  EXPECT_EQ(FieldNames(ValidateStepOptions(o)), (std::vector<std::string>{"step.solid", "step.all_solids"}));
  PartLoadOptions tiny = testing::InProcessStep();
  tiny.step.deflection = 1e-6;  // below 1e-5 x the bracket's 127 mm diagonal
  auto part = LoadPartFile(testing::StepPath("l_bracket_caxif.stp"), tiny);
  ASSERT_FALSE(part.ok());
  EXPECT_THAT(std::string(part.status().message()), HasSubstr("below the limit"));
}

TEST(StepReader, CancelledStopTokenStopsTheRead) {
  StopToken stop;
  stop.RequestStop();
  auto part = LoadPartFile(testing::StepPath("l_bracket_caxif.stp"), testing::InProcessStep(), stop);
  ASSERT_FALSE(part.ok());
  EXPECT_EQ(part.status().code(), absl::StatusCode::kCancelled);
}

TEST(StepReader, SameFileGivesTheSameMeshTwice) {
  auto a = LoadPartFile(testing::StepPath("plate_caxif.stp"), testing::InProcessStep());
  auto b = LoadPartFile(testing::StepPath("plate_caxif.stp"), testing::InProcessStep());
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_EQ(a->loaded.mesh.faces, b->loaded.mesh.faces);
  EXPECT_EQ(a->source.triangle_face, b->source.triangle_face);
  ASSERT_EQ(a->loaded.mesh.vertices.size(), b->loaded.mesh.vertices.size());
  for (size_t v = 0; v < a->loaded.mesh.vertices.size(); ++v) {
    EXPECT_EQ(a->loaded.mesh.vertices[v], b->loaded.mesh.vertices[v]);
  }
}

}  // namespace
}  // namespace sp
