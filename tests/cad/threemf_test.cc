// 3MF input: build items with transforms, components, units, bad packages; and a 3MF written from
// an STL mesh plans exactly like the STL.
#include <string>

#include "core/cad/load_part.h"
#include "core/cad/threemf_io.h"
#include "core/mesh/mesh_reader.h"
#include "core/mesh/mesh_writer.h"
#include "core/mesh/part_generators.h"
#include "core/plan/plan_setups.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/mesh/test_files.h"

namespace sp {
namespace {

using ::testing::HasSubstr;

// A stepped block with a pocket whose coordinates are multiples of 1/4: exact in float and in the
// six decimals lib3mf 1.8's writer prints (it truncates "%f"-style), so the 3MF holds exactly the
// STL's numbers.
TriangleMesh PocketBlock() {
  return VoxelSolid({0, 1, 2.5, 3.25, 4}, {0, 1, 2, 3}, {0, 0.5, 1.25, 2}, [](int i, int j, int k) {
    if (k == 2 && (i == 1 || i == 2) && j == 1) return false;  // pocket from the top
    if (k == 2 && i == 3) return false;                        // step
    return true;
  });
}

ThreeMfModel OneObject(const TriangleMesh& mesh, const Affine3& placement = kIdentityAffine) {
  ThreeMfModel model;
  model.objects.push_back({mesh, {}});
  model.build.push_back({0, placement});
  return model;
}

TEST(ThreeMf, MeshOfAnStlPlansExactlyLikeTheStl) {
  const TriangleMesh block = PocketBlock();
  const std::string stl = testing::WriteScratch("pocket_block.stl", SerializeStl(block, StlEncoding::kBinary));
  auto bytes = Write3mf(OneObject(block));
  ASSERT_TRUE(bytes.ok()) << bytes.status();
  auto from_3mf = LoadPartBytes(*bytes, MeshFormat::k3mf, "pocket_block.3mf");
  ASSERT_TRUE(from_3mf.ok()) << from_3mf.status();
  auto from_stl = LoadMeshFile(stl);
  ASSERT_TRUE(from_stl.ok());
  EXPECT_EQ(from_3mf->source.format, "3mf");
  EXPECT_EQ(from_3mf->source.unit.name, "mm");
  EXPECT_EQ(from_3mf->source.mesh_objects, 1);
  EXPECT_FALSE(from_3mf->source.has_cad_faces());
  EXPECT_TRUE(from_stl->report.closed);
  // Same vertices bit for bit, same faces, same report.
  ASSERT_EQ(from_3mf->loaded.mesh.vertices.size(), from_stl->mesh.vertices.size());
  for (size_t v = 0; v < from_stl->mesh.vertices.size(); ++v) {
    ASSERT_EQ(from_3mf->loaded.mesh.vertices[v], from_stl->mesh.vertices[v]) << "vertex " << v;
  }
  EXPECT_EQ(from_3mf->loaded.mesh.faces, from_stl->mesh.faces);
  EXPECT_EQ(from_3mf->loaded.report.faces_reoriented, from_stl->report.faces_reoriented);

  PlanOptions options;
  options.tool.radius = 0.2;
  options.directions = 64;
  options.clusters = 16;
  auto plan_3mf = PlanSetups(from_3mf->loaded, options);
  auto plan_stl = PlanSetups(*from_stl, options);
  ASSERT_TRUE(plan_3mf.ok() && plan_stl.ok());
  EXPECT_EQ(plan_3mf->face_setup, plan_stl->face_setup);
  ASSERT_EQ(plan_3mf->setups.size(), plan_stl->setups.size());
  for (size_t k = 0; k < plan_stl->setups.size(); ++k) {
    EXPECT_EQ(plan_3mf->setups[k].direction, plan_stl->setups[k].direction);
  }
  EXPECT_EQ(plan_3mf->served_quality, plan_stl->served_quality);
}

TEST(ThreeMf, BuildItemTransformsAndComponentsArePlaced) {
  const TriangleMesh sphere = Icosphere(1.0, 1);
  const Affine3 shift_x = {1, 0, 0, 10, 0, 1, 0, 0, 0, 0, 1, 0};
  const Affine3 turn_z = {0, -1, 0, 0, 1, 0, 0, 0, 0, 0, 1, 5};  // 90 degrees about z, then up 5
  ThreeMfModel model;
  model.unit = "inch";
  model.objects.push_back({sphere, {}});                                // object 0: the sphere
  model.objects.push_back({{}, {{0, kIdentityAffine}, {0, shift_x}}});  // object 1: two spheres
  model.build.push_back({1, turn_z});
  model.build.push_back({0, kIdentityAffine});
  auto bytes = Write3mf(model);
  ASSERT_TRUE(bytes.ok()) << bytes.status();
  auto t = Read3mf(*bytes, "parts.3mf");
  ASSERT_TRUE(t.ok()) << t.status();
  EXPECT_EQ(t->source.unit.name, "inch");
  EXPECT_EQ(t->source.unit.millimetres, 25.4);
  EXPECT_EQ(t->source.mesh_objects, 3);
  const size_t nv = sphere.vertices.size();
  ASSERT_EQ(t->soup.points.size(), 3 * nv);
  EXPECT_EQ(t->soup.polygon_count(), static_cast<int64_t>(3 * sphere.faces.size()));
  for (size_t v = 0; v < nv; ++v) {
    const Vec3 p = sphere.vertices[v];
    const Vec3 first{-p.y, p.x, p.z + 5};        // turn_z(identity(p))
    const Vec3 second{-p.y, p.x + 10, p.z + 5};  // turn_z(shift_x(p))
    EXPECT_LT(Norm(t->soup.points[v] - first), 1e-6) << v;
    EXPECT_LT(Norm(t->soup.points[nv + v] - second), 1e-6) << v;
    EXPECT_LT(Norm(t->soup.points[2 * nv + v] - p), 1e-6) << v;
  }
}

TEST(ThreeMf, UnitsAreReported) {
  for (const char* unit : {"micron", "mm", "cm", "inch", "foot", "m"}) {
    ThreeMfModel model = OneObject(Icosphere(1.0, 0));
    model.unit = unit;
    auto bytes = Write3mf(model);
    ASSERT_TRUE(bytes.ok());
    auto t = Read3mf(*bytes, "u.3mf");
    ASSERT_TRUE(t.ok()) << t.status();
    EXPECT_EQ(t->source.unit.name, unit);
  }
}

TEST(ThreeMf, BadPackagesAreCleanErrorsNamingTheFile) {
  auto good = Write3mf(OneObject(Icosphere(1.0, 0)));
  ASSERT_TRUE(good.ok());
  const std::string cases[] = {"", "not a zip", std::string("PK\x03\x04", 4) + std::string(100, '\0'),
                               good->substr(0, good->size() / 2)};
  for (const std::string& bytes : cases) {
    auto t = LoadPartBytes(bytes, MeshFormat::k3mf, "bad.3mf");
    ASSERT_FALSE(t.ok());
    EXPECT_EQ(t.status().code(), absl::StatusCode::kInvalidArgument) << t.status();
    EXPECT_THAT(std::string(t.status().message()), HasSubstr("bad.3mf"));
  }
  ThreeMfModel empty;
  empty.objects.push_back({Icosphere(1.0, 0), {}});  // no build item
  auto no_items = Write3mf(empty);
  ASSERT_TRUE(no_items.ok());
  auto t = Read3mf(*no_items, "empty.3mf");
  ASSERT_FALSE(t.ok());
  EXPECT_THAT(std::string(t.status().message()), HasSubstr("no build item"));
}

TEST(ThreeMf, TriangleLimitIsEnforcedBeforeCopying) {
  auto bytes = Write3mf(OneObject(Icosphere(1.0, 2)));
  ASSERT_TRUE(bytes.ok());
  ReadLimits limits;
  limits.max_elements = 10;
  auto t = Read3mf(*bytes, "big.3mf", limits);
  ASSERT_FALSE(t.ok());
  EXPECT_THAT(std::string(t.status().message()), HasSubstr("more than 10"));
}

}  // namespace
}  // namespace sp
