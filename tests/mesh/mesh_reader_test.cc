// Readers: every format gives the same mesh for the same part; every bad input gets a clear error.
#include <cmath>
#include <cstring>
#include <string>

#include "core/mesh/load_mesh.h"
#include "core/mesh/mesh_writer.h"
#include "core/mesh/part_generators.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/mesh/test_files.h"

namespace sp {
namespace {

using ::testing::HasSubstr;

// Coordinates rounded to float, so binary STL (float) and the text formats hold the same values.
TriangleMesh FloatRounded(TriangleMesh mesh) {
  for (Vec3& v : mesh.vertices) {
    v = {static_cast<float>(v.x), static_cast<float>(v.y), static_cast<float>(v.z)};
  }
  return mesh;
}

TriangleMesh TestPart() {
  auto part = MakePart("sphere", {.resolution = 1});
  EXPECT_TRUE(part.ok());
  return FloatRounded(*part);
}

void ExpectSameMesh(const TriangleMesh& a, const TriangleMesh& b) {
  ASSERT_EQ(a.vertices.size(), b.vertices.size());
  ASSERT_EQ(a.faces.size(), b.faces.size());
  for (size_t i = 0; i < a.vertices.size(); ++i) EXPECT_EQ(a.vertices[i], b.vertices[i]) << "vertex " << i;
  for (size_t f = 0; f < a.faces.size(); ++f) EXPECT_EQ(a.faces[f], b.faces[f]) << "face " << f;
}

absl::StatusOr<LoadedMesh> LoadBytes(const std::string& bytes, MeshFormat format) {
  return LoadMeshBytes(bytes, format, "test-input");
}

TEST(MeshReader, EveryFormatOfOnePartGivesTheSameMesh) {
  const TriangleMesh part = TestPart();
  auto reference = LoadBytes(SerializeObj(part), MeshFormat::kObj);
  ASSERT_TRUE(reference.ok()) << reference.status();
  // Loading renumbers vertices by first use; each face keeps its corner positions and index.
  ASSERT_EQ(reference->mesh.faces.size(), part.faces.size());
  for (size_t f = 0; f < part.faces.size(); ++f) {
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(reference->mesh.vertices[reference->mesh.faces[f][k]], part.vertices[part.faces[f][k]]);
    }
  }
  const std::pair<std::string, MeshFormat> encodings[] = {
      {SerializeStl(part, StlEncoding::kBinary), MeshFormat::kStl},
      {SerializeStl(part, StlEncoding::kAscii), MeshFormat::kStl},
      {SerializeOff(part), MeshFormat::kOff},
      {SerializePly(part, PlyEncoding::kAscii), MeshFormat::kPly},
      {SerializePly(part, PlyEncoding::kBinaryLittleEndian), MeshFormat::kPly},
      {SerializePly(part, PlyEncoding::kBinaryBigEndian), MeshFormat::kPly},
  };
  int encoding_index = 0;
  for (const auto& [bytes, format] : encodings) {
    SCOPED_TRACE(encoding_index++);
    auto loaded = LoadBytes(bytes, format);
    ASSERT_TRUE(loaded.ok()) << loaded.status();
    ExpectSameMesh(loaded->mesh, reference->mesh);
    EXPECT_TRUE(loaded->report.closed);
  }
}

TEST(MeshReader, BinaryStlWhoseHeaderStartsWithSolidIsReadAsBinary) {
  const TriangleMesh part = TestPart();
  std::string bytes = SerializeStl(part, StlEncoding::kBinary);
  std::memcpy(bytes.data(), "solid misleading header", 23);
  auto loaded = LoadBytes(bytes, MeshFormat::kStl);
  ASSERT_TRUE(loaded.ok()) << loaded.status();
  EXPECT_EQ(loaded->mesh.faces.size(), part.faces.size());
}

TEST(MeshReader, ExampleBinaryStlStartingWithSolidReads) {
  auto loaded = LoadMeshFile(testing::ExamplePath("bracket_idler_riser.stl"));
  ASSERT_TRUE(loaded.ok()) << loaded.status();
  EXPECT_EQ(loaded->report.face_count, 1572);
}

TEST(MeshReader, PolygonsAreFanTriangulatedInOrder) {
  const std::string obj =
      "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv -1 0.5 0\n"
      "f 1 2 3 4\n"
      "f 1 4 5\n";
  auto loaded = LoadBytes(obj, MeshFormat::kObj);
  ASSERT_TRUE(loaded.ok()) << loaded.status();
  ASSERT_EQ(loaded->mesh.faces.size(), 3u);
  EXPECT_EQ(loaded->mesh.faces[0], (Face{0, 1, 2}));
  EXPECT_EQ(loaded->mesh.faces[1], (Face{0, 2, 3}));
  EXPECT_EQ(loaded->mesh.faces[2], (Face{0, 3, 4}));
}

TEST(MeshReader, ObjNegativeIndicesAndSlashesAreUnderstood) {
  const std::string obj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf -3/1 -2/1 -1/1\n";
  auto loaded = LoadBytes(obj, MeshFormat::kObj);
  ASSERT_TRUE(loaded.ok()) << loaded.status();
  EXPECT_EQ(loaded->mesh.faces[0], (Face{0, 1, 2}));
}

struct BadInput {
  const char* name;
  MeshFormat format;
  std::string bytes;
  const char* expected_message;
};

std::string TruncatedBinaryStl() {
  std::string bytes = SerializeStl(TestPart(), StlEncoding::kBinary);
  bytes.resize(bytes.size() - 10);
  return bytes;
}

std::string BinaryPlyWithNan() {
  TriangleMesh part = TestPart();
  part.vertices[3].y = std::nan("");
  return SerializePly(part, PlyEncoding::kBinaryLittleEndian);
}

std::string TruncatedBinaryPly() {
  std::string bytes = SerializePly(TestPart(), PlyEncoding::kBinaryLittleEndian);
  bytes.resize(bytes.size() / 2);
  return bytes;
}

class MeshReaderBadInput : public ::testing::TestWithParam<BadInput> {};

TEST_P(MeshReaderBadInput, IsRejectedWithAClearMessage) {
  const BadInput& c = GetParam();
  auto loaded = LoadBytes(c.bytes, c.format);
  ASSERT_FALSE(loaded.ok()) << c.name;
  EXPECT_EQ(loaded.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(loaded.status().message()), HasSubstr("test-input"));
  EXPECT_THAT(std::string(loaded.status().message()), HasSubstr(c.expected_message));
}

INSTANTIATE_TEST_SUITE_P(
    Cases, MeshReaderBadInput,
    ::testing::Values(
        BadInput{"empty", MeshFormat::kStl, "", "empty"},
        BadInput{"truncated_binary_stl", MeshFormat::kStl, TruncatedBinaryStl(), "truncated"},
        BadInput{"short_stl", MeshFormat::kStl, std::string(20, '\x01'), "too short"},
        BadInput{"ascii_stl_nan", MeshFormat::kStl,
                 "solid a\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex nan 0 0\n"
                 "vertex 0 1 0\nendloop\nendfacet\nendsolid\n",
                 "line 5"},
        BadInput{"ascii_stl_cut", MeshFormat::kStl, "solid a\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\n",
                 "truncated"},
        BadInput{"ascii_stl_two_vertices", MeshFormat::kStl,
                 "solid a\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nendloop\n"
                 "endfacet\nendsolid\n",
                 "at least three"},
        BadInput{"obj_inf", MeshFormat::kObj, "v 0 0 0\nv inf 0 0\nv 0 1 0\nf 1 2 3\n", "not finite"},
        BadInput{"obj_index_out_of_range", MeshFormat::kObj, "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n", "out of range"},
        BadInput{"obj_zero_index", MeshFormat::kObj, "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n", "not a vertex index"},
        BadInput{"obj_two_corners", MeshFormat::kObj, "v 0 0 0\nv 1 0 0\nf 1 2\n", "at least three"},
        BadInput{"obj_no_faces", MeshFormat::kObj, "v 0 0 0\nv 1 0 0\nv 0 1 0\n", "no faces"},
        BadInput{"off_index_out_of_range", MeshFormat::kOff, "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n",
                 "out of range"},
        BadInput{"off_two_corners", MeshFormat::kOff, "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n2 0 1\n", "at least three"},
        BadInput{"off_truncated", MeshFormat::kOff, "OFF\n3 1 0\n0 0 0\n1 0 0\n", "truncated"},
        BadInput{"off_no_header", MeshFormat::kOff, "3 1 0\n0 0 0\n", "OFF"},
        BadInput{"off_huge_count", MeshFormat::kOff, "OFF\n99999999999 1 0\n", "outside the accepted range"},
        BadInput{"ply_nan", MeshFormat::kPly, BinaryPlyWithNan(), "not finite"},
        BadInput{"ply_truncated", MeshFormat::kPly, TruncatedBinaryPly(), "truncated"},
        BadInput{"ply_index_out_of_range", MeshFormat::kPly,
                 "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                 "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
                 "0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n",
                 "out of range"},
        BadInput{"ply_two_corners", MeshFormat::kPly,
                 "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                 "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
                 "0 0 0\n1 0 0\n0 1 0\n2 0 1\n",
                 "at least three"},
        BadInput{"ply_no_end_header", MeshFormat::kPly, "ply\nformat ascii 1.0\nelement vertex 3\n", "end_header"},
        BadInput{"ply_huge_binary_count", MeshFormat::kPly,
                 "ply\nformat binary_little_endian 1.0\nelement vertex 40000000\nproperty float x\n"
                 "property float y\nproperty float z\nend_header\n",
                 "too short"}),
    [](const ::testing::TestParamInfo<BadInput>& info) { return std::string(info.param.name); });

TEST(MeshReader, MissingFileIsNotFoundAndNamesThePath) {
  auto loaded = LoadMeshFile("/nonexistent/part.stl");
  ASSERT_FALSE(loaded.ok());
  EXPECT_EQ(loaded.status().code(), absl::StatusCode::kNotFound);
  EXPECT_THAT(std::string(loaded.status().message()), HasSubstr("/nonexistent/part.stl"));
}

TEST(MeshReader, DirectoryIsRejectedAsUnreadable) {
  const std::string dir = testing::ScratchPath("a_directory.stl");
  std::filesystem::create_directories(dir);
  auto loaded = LoadMeshFile(dir);
  ASSERT_FALSE(loaded.ok());
  EXPECT_EQ(loaded.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(loaded.status().message()), HasSubstr("not a regular file"));
}

TEST(MeshReader, UnknownExtensionIsRejected) {
  const std::string path = testing::WriteScratch("part.iges", "IGES");
  auto loaded = LoadMeshFile(path);
  ASSERT_FALSE(loaded.ok());
  EXPECT_THAT(std::string(loaded.status().message()), HasSubstr("unknown extension '.iges'"));
}

TEST(MeshReader, CadFormatsAreLeftToCoreCad) {
  EXPECT_EQ(*MeshFormatFromPath("a/part.STP"), MeshFormat::kStep);
  EXPECT_EQ(*MeshFormatFromPath("part.step"), MeshFormat::kStep);
  EXPECT_EQ(*MeshFormatFromPath("part.3mf"), MeshFormat::k3mf);
  auto loaded = LoadMeshFile(testing::WriteScratch("part.step", "ISO-10303-21;"));
  ASSERT_FALSE(loaded.ok());
  EXPECT_THAT(std::string(loaded.status().message()), HasSubstr("CAD format"));
}

TEST(MeshReader, ArraysWithBadIndexOrNanAreRejected) {
  auto bad_index = LoadMeshArrays({0, 0, 0, 1, 0, 0, 0, 1, 0}, {0, 1, 3}, "request.mesh");
  ASSERT_FALSE(bad_index.ok());
  EXPECT_THAT(std::string(bad_index.status().message()), HasSubstr("triangle 0 has vertex index 3"));
  auto nan = LoadMeshArrays({0, 0, 0, 1, std::nan(""), 0, 0, 1, 0}, {0, 1, 2}, "request.mesh");
  ASSERT_FALSE(nan.ok());
  EXPECT_THAT(std::string(nan.status().message()), HasSubstr("vertex 1"));
  auto ragged = LoadMeshArrays({0, 0, 0, 1}, {0, 1, 2}, "request.mesh");
  ASSERT_FALSE(ragged.ok());
  EXPECT_THAT(std::string(ragged.status().message()), HasSubstr("multiple of 3"));
}

TEST(MeshReader, ElementLimitIsEnforced) {
  LoadOptions options;
  options.limits.max_elements = 10;
  auto loaded = LoadMeshBytes(SerializeStl(TestPart(), StlEncoding::kBinary), MeshFormat::kStl, "test-input", options);
  ASSERT_FALSE(loaded.ok());
  EXPECT_THAT(std::string(loaded.status().message()), HasSubstr("outside the accepted range"));
}

}  // namespace
}  // namespace sp
