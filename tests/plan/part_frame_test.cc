#include "core/plan/part_frame.h"

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "core/mesh/part_generators.h"
#include "core/plan/face_assignment.h"
#include "gtest/gtest.h"

namespace sp {
namespace {

// Rotation matrix (rows) of a unit quaternion drawn from a fixed seed.
struct Turn {
  Vec3 rows[3];
  Vec3 shift;
  Vec3 Apply(const Vec3& v) const { return {Dot(rows[0], v), Dot(rows[1], v), Dot(rows[2], v)}; }
};

Turn RandomTurn(std::mt19937_64& rng) {
  std::normal_distribution<double> g;
  double w = g(rng), x = g(rng), y = g(rng), z = g(rng);
  const double n = std::sqrt(w * w + x * x + y * y + z * z);
  w /= n, x /= n, y /= n, z /= n;
  Turn t;
  t.rows[0] = {1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)};
  t.rows[1] = {2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)};
  t.rows[2] = {2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)};
  t.shift = Vec3{g(rng), g(rng), g(rng)} * 50.0;
  return t;
}

// The part turned and moved, its coordinates rounded to float as a binary STL would store them.
TriangleMesh Turned(const TriangleMesh& mesh, const Turn& t) {
  TriangleMesh out = mesh;
  for (Vec3& v : out.vertices) {
    const Vec3 w = t.Apply(v) + t.shift;
    v = {static_cast<float>(w.x), static_cast<float>(w.y), static_cast<float>(w.z)};
  }
  return out;
}

PartFrame FrameOf(const TriangleMesh& mesh) {
  return ComputePartFrame(MakeFaceFrame(mesh, std::vector<bool>(mesh.faces.size(), true)));
}

void ExpectFrame(const PartFrame& f) {
  EXPECT_NEAR(Norm(f.x), 1.0, 1e-12);
  EXPECT_NEAR(Norm(f.y), 1.0, 1e-12);
  EXPECT_NEAR(Norm(f.z), 1.0, 1e-12);
  EXPECT_NEAR(Dot(f.x, f.y), 0.0, 1e-12);
  EXPECT_NEAR(Dot(f.x, f.z), 0.0, 1e-12);
  EXPECT_NEAR(Dot(Cross(f.x, f.y), f.z), 1.0, 1e-12);
}

// A tetrahedron whose four faces have four different areas: its frame has no ties, so a turned
// copy must get exactly the turned frame.
TriangleMesh Tetrahedron() {
  TriangleMesh m;
  m.vertices = {{0, 0, 0}, {4, 0, 0}, {0, 3, 0}, {0, 0, 2}};
  m.faces = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  return m;
}

TEST(PartFrame, AnAsymmetricPartGetsTheTurnedFrameWhereverItSits) {
  const TriangleMesh tet = Tetrahedron();
  const PartFrame base = FrameOf(tet);
  ExpectFrame(base);
  EXPECT_TRUE(base.from_planar_faces);
  // z is the largest face's normal (the slanted one), x the next largest's (the face z = 0, normal
  // -Z) made orthogonal to z.
  EXPECT_NEAR(Dot(base.z, Normalized({6, 8, 12})), 1.0, 1e-12);
  const Vec3 second{0, 0, -1};
  EXPECT_NEAR(Dot(base.x, Normalized(second - base.z * Dot(second, base.z))), 1.0, 1e-12);
  std::mt19937_64 rng(7);
  for (int k = 0; k < 5; ++k) {
    const Turn t = RandomTurn(rng);
    const PartFrame turned = FrameOf(Turned(tet, t));
    ExpectFrame(turned);
    // Float coordinates near 50 are rounded by up to 2e-6 on faces a few units wide.
    EXPECT_LT(AngleBetween(turned.x, t.Apply(base.x)), 1e-5) << "rotation " << k;
    EXPECT_LT(AngleBetween(turned.y, t.Apply(base.y)), 1e-5) << "rotation " << k;
    EXPECT_LT(AngleBetween(turned.z, t.Apply(base.z)), 1e-5) << "rotation " << k;
    // The same direction gets the same part-axis name and angle.
    std::string a, b;
    const Vec3 d = Normalized({0.3, -0.2, 0.9});
    const double angle_a = NearestFrameAxis(base, d, &a);
    const double angle_b = NearestFrameAxis(turned, t.Apply(d), &b);
    EXPECT_EQ(a, b);
    EXPECT_NEAR(angle_a, angle_b, 1e-5);
  }
}

// A box has equally large opposite faces (and a cube three equal pairs): several frames are
// equally good, and a turned copy may get any of them. Accepted: the turned frame, turned back,
// is a signed permutation of the unturned one (a symmetry of the box), and right-handed.
TEST(PartFrame, ABoxGetsOneOfItsSymmetricFramesWhereverItSits) {
  auto box = MakePart("box", {});
  ASSERT_TRUE(box.ok());
  const PartFrame base = FrameOf(*box);
  ExpectFrame(base);
  std::mt19937_64 rng(11);
  for (int k = 0; k < 5; ++k) {
    const Turn t = RandomTurn(rng);
    const PartFrame turned = FrameOf(Turned(*box, t));
    ExpectFrame(turned);
    // Back in the box's coordinates: each axis along one of the unturned frame's axes.
    const Vec3 back_rows[3] = {{t.rows[0].x, t.rows[1].x, t.rows[2].x},
                               {t.rows[0].y, t.rows[1].y, t.rows[2].y},
                               {t.rows[0].z, t.rows[1].z, t.rows[2].z}};
    for (const Vec3& axis : {turned.x, turned.y, turned.z}) {
      const Vec3 b{Dot(back_rows[0], axis), Dot(back_rows[1], axis), Dot(back_rows[2], axis)};
      const double best = std::max({std::abs(Dot(b, base.x)), std::abs(Dot(b, base.y)), std::abs(Dot(b, base.z))});
      EXPECT_GT(best, std::cos(1e-5)) << "rotation " << k;
    }
  }
}

TEST(PartFrame, APartOnTheFilesAxesGetsSignedFileAxesExactly) {
  for (const std::string name : {"box", "pocket_box", "slot", "overhang"}) {
    auto part = MakePart(name, {});
    ASSERT_TRUE(part.ok());
    const PartFrame f = FrameOf(*part);
    ExpectFrame(f);
    EXPECT_TRUE(f.from_planar_faces);
    for (const Vec3& axis : {f.x, f.y, f.z}) {
      EXPECT_EQ(std::abs(axis.x) + std::abs(axis.y) + std::abs(axis.z), 1.0) << name;
    }
  }
}

TEST(PartFrame, APartWithoutPlanarFacesKeepsTheFilesAxes) {
  auto sphere = MakePart("sphere", {});
  ASSERT_TRUE(sphere.ok());
  const PartFrame f = FrameOf(*sphere);
  EXPECT_FALSE(f.from_planar_faces);
  EXPECT_EQ(f.x, (Vec3{1, 0, 0}));
  EXPECT_EQ(f.y, (Vec3{0, 1, 0}));
  EXPECT_EQ(f.z, (Vec3{0, 0, 1}));
  std::string name;
  EXPECT_NEAR(NearestFrameAxis(f, Normalized({0.1, -1, 0}), &name), std::atan(0.1), 1e-12);
  EXPECT_EQ(name, "-Y");
}

}  // namespace
}  // namespace sp
