// The mesh loader stops when its StopToken fires (a server's deadline or cancel reaching a request
// still being parsed): every reader polls it every 65,536 lines or elements, welding and the
// validation report between their steps. A token stopped before the call must end every format's
// parse of a 72,000-triangle part with its status, and an unstopped token must change nothing.
#include <string>
#include <vector>

#include "core/common/stop_token.h"
#include "core/mesh/load_mesh.h"
#include "core/mesh/mesh_writer.h"
#include "core/mesh/part_generators.h"
#include "gtest/gtest.h"

namespace sp {
namespace {

struct Encoded {
  std::string name;
  MeshFormat format;
  std::string bytes;
};

std::vector<Encoded> EveryEncoding(const TriangleMesh& mesh) {
  return {{"binary STL", MeshFormat::kStl, SerializeStl(mesh, StlEncoding::kBinary)},
          {"ASCII STL", MeshFormat::kStl, SerializeStl(mesh, StlEncoding::kAscii)},
          {"OBJ", MeshFormat::kObj, SerializeObj(mesh)},
          {"OFF", MeshFormat::kOff, SerializeOff(mesh)},
          {"ASCII PLY", MeshFormat::kPly, SerializePly(mesh, PlyEncoding::kAscii)},
          {"binary PLY", MeshFormat::kPly, SerializePly(mesh, PlyEncoding::kBinaryLittleEndian)}};
}

TEST(LoadCancel, AStoppedTokenEndsEveryReaderWithItsStatus) {
  const TriangleMesh torus = Torus(20, 8, 300, 120);  // 72,000 triangles: past one poll interval
  ASSERT_GT(torus.faces.size(), 65536u);
  StopToken cancelled;
  cancelled.RequestStop();
  StopToken expired;
  expired.SetDeadline(StopToken::Clock::now());
  for (const Encoded& e : EveryEncoding(torus)) {
    SCOPED_TRACE(e.name);
    auto soup = ParsePolygonSoup(e.bytes, e.format, "part", {}, cancelled);
    EXPECT_EQ(soup.status().code(), absl::StatusCode::kCancelled) << soup.status();
    auto late = LoadMeshBytes(e.bytes, e.format, "part", {}, expired);
    EXPECT_EQ(late.status().code(), absl::StatusCode::kDeadlineExceeded) << late.status();
    auto loaded = LoadMeshBytes(e.bytes, e.format, "part", {}, StopToken());
    ASSERT_TRUE(loaded.ok()) << loaded.status();
    EXPECT_EQ(loaded->mesh.faces.size(), torus.faces.size());
  }
}

TEST(LoadCancel, WeldingAndTheReportStopOnSmallPartsToo) {
  // Fewer than 65,536 lines: the reader finishes, the steps after it see the token.
  const TriangleMesh small = Torus(20, 8, 12, 6);
  StopToken cancelled;
  cancelled.RequestStop();
  const std::string bytes = SerializeObj(small);
  EXPECT_EQ(LoadMeshBytes(bytes, MeshFormat::kObj, "part", {}, cancelled).status().code(),
            absl::StatusCode::kCancelled);
  TriangleMesh mesh = small;
  EXPECT_EQ(AnalyzeAndOrient(mesh, {}, cancelled).status().code(), absl::StatusCode::kCancelled);
  // The token-less form and a token nobody stops give the same report.
  TriangleMesh a = small, b = small;
  const MeshReport plain = AnalyzeAndOrient(a);
  auto polled = AnalyzeAndOrient(b, {}, StopToken());
  ASSERT_TRUE(polled.ok());
  EXPECT_EQ(plain.face_count, polled->face_count);
  EXPECT_EQ(plain.closed, polled->closed);
  EXPECT_EQ(plain.surface_area, polled->surface_area);
  EXPECT_EQ(a.faces, b.faces);
}

}  // namespace
}  // namespace sp
