// UploadPlan's reassembly (server/upload_assembly.h): any legal chunking of the bytes gives back
// the request StreamPlan would get; every malformed upload is refused with the field it breaks,
// limits before anything is buffered; SHA-256 against the FIPS 180-4 examples.
#include "server/upload_assembly.h"

#include <cstring>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "api/sha256.h"
#include "gtest/gtest.h"

namespace sp::testing {
namespace {

namespace v1 = ::setupplanner::v1;
using server::kMaxChunkBytes;
using server::kMinChunkBytes;
using server::UploadAssembly;

std::string Sha(const std::string& bytes) {
  api::Sha256 digest;
  digest.Update(bytes);
  return digest.Finish();
}

TEST(Sha256, MatchesTheStandardExamples) {
  EXPECT_EQ(api::ToHex(Sha("abc")), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(api::ToHex(Sha("")), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  // Incremental updates across block boundaries give the one-shot digest.
  const std::string text(1000, 'a');
  api::Sha256 pieces;
  for (size_t i = 0; i < text.size(); i += 37) pieces.Update(text.substr(i, 37));
  EXPECT_EQ(pieces.Finish(), Sha(text));
  EXPECT_EQ(api::ToHex(Sha(std::string(1'000'000, 'a'))),
            "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

std::string RandomBytes(size_t n, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::string bytes(n, '\0');
  for (char& c : bytes) c = static_cast<char>(rng());
  return bytes;
}

v1::UploadRequest FileHeader(const std::string& bytes) {
  v1::UploadRequest message;
  v1::UploadHeader* header = message.mutable_header();
  header->mutable_request()->mutable_tool()->set_radius(0.5);
  header->mutable_request()->mutable_options()->set_seed(3);
  header->mutable_file()->set_format(v1::MESH_FORMAT_STL);
  header->mutable_file()->set_name("part.stl");
  header->set_total_size(static_cast<int64_t>(bytes.size()));
  header->set_sha256(Sha(bytes));
  return message;
}

v1::UploadRequest Chunk(const std::string& bytes) {
  v1::UploadRequest message;
  message.set_chunk(bytes);
  return message;
}

// Splits `bytes` into legal chunks of random sizes (64 KiB .. 1 MiB, the last shorter).
std::vector<std::string> RandomChunks(const std::string& bytes, std::mt19937_64& rng) {
  std::uniform_int_distribution<int64_t> size(kMinChunkBytes, kMaxChunkBytes);
  std::vector<std::string> chunks;
  for (size_t at = 0; at < bytes.size();) {
    const size_t n = std::min(bytes.size() - at, static_cast<size_t>(size(rng)));
    chunks.push_back(bytes.substr(at, n));
    at += n;
  }
  return chunks;
}

TEST(UploadAssembly, AnyLegalChunkingGivesTheFileRequest) {
  std::mt19937_64 rng(11);
  for (size_t n :
       {size_t{1}, size_t{65535}, size_t{65536}, size_t{1 << 20}, size_t{(1 << 20) + 1}, size_t{3'333'333}}) {
    SCOPED_TRACE(n);
    const std::string bytes = RandomBytes(n, n);
    UploadAssembly assembly(int64_t{1} << 30, 0);
    v1::UploadRequest header = FileHeader(bytes);
    const v1::PlanRequest expected_options = header.header().request();
    ASSERT_TRUE(assembly.Add(&header).ok());
    for (const std::string& chunk : RandomChunks(bytes, rng)) {
      v1::UploadRequest message = Chunk(chunk);
      ASSERT_TRUE(assembly.Add(&message).ok());
    }
    auto request = assembly.Finish();
    ASSERT_TRUE(request.ok()) << request.status();
    EXPECT_EQ(request->mesh().file().data(), bytes);
    EXPECT_EQ(request->mesh().file().format(), v1::MESH_FORMAT_STL);
    EXPECT_EQ(request->mesh().file().name(), "part.stl");
    EXPECT_EQ(request->tool().radius(), expected_options.tool().radius());
    EXPECT_EQ(request->options().seed(), 3u);
  }
}

TEST(UploadAssembly, ArraysLayoutDecodesLittleEndianDoublesAndUint32Indices) {
  const std::vector<double> coordinates = {0, 0, 0, 1.5, -2.25, 1e300, 0, 1, 3};
  const std::vector<uint32_t> indices = {0, 1, 2, 2, 1, 0};
  std::string bytes;
  for (double v : coordinates) {
    uint64_t word;
    std::memcpy(&word, &v, 8);
    for (int i = 0; i < 8; ++i) bytes.push_back(static_cast<char>(word >> (8 * i)));
  }
  for (uint32_t v : indices) {
    for (int i = 0; i < 4; ++i) bytes.push_back(static_cast<char>(v >> (8 * i)));
  }
  v1::UploadRequest header = FileHeader(bytes);
  header.mutable_header()->mutable_arrays()->set_vertices(3);
  header.mutable_header()->mutable_arrays()->set_faces(2);
  UploadAssembly assembly(int64_t{1} << 20, 10);
  ASSERT_TRUE(assembly.Add(&header).ok());
  v1::UploadRequest chunk = Chunk(bytes);
  ASSERT_TRUE(assembly.Add(&chunk).ok());
  auto request = assembly.Finish();
  ASSERT_TRUE(request.ok()) << request.status();
  ASSERT_TRUE(request->mesh().has_arrays());
  EXPECT_EQ(
      std::vector<double>(request->mesh().arrays().coordinates().begin(), request->mesh().arrays().coordinates().end()),
      coordinates);
  EXPECT_EQ(std::vector<int64_t>(request->mesh().arrays().indices().begin(), request->mesh().arrays().indices().end()),
            std::vector<int64_t>(indices.begin(), indices.end()));
}

struct Refusal {
  absl::StatusCode code;
  std::string message_start;
};

// Feeds `header` then `chunks`; the first refusal (or Finish's) is returned.
absl::Status Upload(v1::UploadRequest header, const std::vector<std::string>& chunks, int64_t max_upload = 1 << 22,
                    int64_t max_faces = 100) {
  UploadAssembly assembly(max_upload, max_faces);
  if (absl::Status s = assembly.Add(&header); !s.ok()) return s;
  for (const std::string& c : chunks) {
    v1::UploadRequest message = Chunk(c);
    if (absl::Status s = assembly.Add(&message); !s.ok()) return s;
  }
  return assembly.Finish().status();
}

void ExpectRefused(const absl::Status& status, absl::StatusCode code, const std::string& start) {
  EXPECT_EQ(status.code(), code) << status;
  EXPECT_EQ(std::string(status.message()).substr(0, start.size()), start) << status;
}

TEST(UploadAssembly, SizeAndDigestMismatchesNameTheHeaderField) {
  const std::string bytes = RandomBytes(200'000, 5);
  std::vector<std::string> chunks = {bytes.substr(0, 100'000), bytes.substr(100'000)};
  // Missing bytes.
  ExpectRefused(Upload(FileHeader(bytes), {chunks[0]}), absl::StatusCode::kInvalidArgument,
                "header.total_size: announced 200000 bytes, received 100000");
  // More than announced: refused at the chunk that would overflow, before it is buffered.
  v1::UploadRequest small = FileHeader(bytes);
  small.mutable_header()->set_total_size(150'000);
  ExpectRefused(Upload(small, chunks), absl::StatusCode::kInvalidArgument,
                "header.total_size: the chunks exceed the announced 150000 bytes (chunk 1 would make 200000)");
  // One flipped bit.
  std::string flipped = chunks[1];
  flipped[777] ^= 1;
  ExpectRefused(Upload(FileHeader(bytes), {chunks[0], flipped}), absl::StatusCode::kInvalidArgument,
                "header.sha256: the chunks' SHA-256 is ");
  v1::UploadRequest short_digest = FileHeader(bytes);
  short_digest.mutable_header()->set_sha256("abc");
  ExpectRefused(Upload(short_digest, chunks), absl::StatusCode::kInvalidArgument,
                "header.sha256: 3 bytes, expected 32");
}

TEST(UploadAssembly, ChunkBoundsAreEnforced) {
  const std::string bytes = RandomBytes(3 << 20, 6);
  ExpectRefused(Upload(FileHeader(bytes), {bytes.substr(0, (1 << 20) + 1)}, 1 << 23),
                absl::StatusCode::kInvalidArgument, "chunk 0: 1048577 bytes, more than the 1 MiB");
  ExpectRefused(Upload(FileHeader(bytes), {bytes.substr(0, 1000), bytes.substr(1000, 1 << 20)}, 1 << 23),
                absl::StatusCode::kInvalidArgument, "chunk 0: 1000 bytes, fewer than 64 KiB");
  ExpectRefused(Upload(FileHeader(bytes), {std::string()}, 1 << 23), absl::StatusCode::kInvalidArgument,
                "chunk 0: empty");
}

TEST(UploadAssembly, LimitsAreResourceExhaustedFromTheHeaderAlone) {
  // Only the header is fed: the refusal cannot depend on buffered bytes.
  v1::UploadRequest big;
  big.mutable_header()->mutable_file()->set_format(v1::MESH_FORMAT_STL);
  big.mutable_header()->set_total_size((int64_t{1} << 22) + 1);
  big.mutable_header()->set_sha256(std::string(32, '\0'));
  UploadAssembly assembly(int64_t{1} << 22, 100);
  ExpectRefused(
      assembly.Add(&big), absl::StatusCode::kResourceExhausted,
      "header.total_size: 4194305 bytes exceed this server's upload limit of 4194304 bytes (--max-upload-mb)");

  v1::UploadRequest faces;
  faces.mutable_header()->mutable_arrays()->set_vertices(3);
  faces.mutable_header()->mutable_arrays()->set_faces(101);
  faces.mutable_header()->set_total_size(3 * 24 + 101 * 12);
  faces.mutable_header()->set_sha256(std::string(32, '\0'));
  UploadAssembly limited(int64_t{1} << 22, 100);
  ExpectRefused(limited.Add(&faces), absl::StatusCode::kResourceExhausted,
                "header.arrays.faces: 101 faces exceed this server's limit of 100 (--max-faces)");
}

TEST(UploadAssembly, MalformedHeadersNameTheField) {
  const std::string bytes = RandomBytes(10, 7);
  struct Case {
    std::function<void(v1::UploadRequest*)> edit;
    std::string message_start;
  };
  const std::vector<Case> cases = {
      {[](v1::UploadRequest* m) { m->mutable_header()->clear_file(); }, "header: neither file nor arrays is set"},
      {[](v1::UploadRequest* m) { m->mutable_header()->mutable_file()->set_format(v1::MESH_FORMAT_UNSPECIFIED); },
       "header.file.format: the file format is not set"},
      {[](v1::UploadRequest* m) { m->mutable_header()->mutable_file()->set_data("x"); },
       "header.file.data: must be empty"},
      {[](v1::UploadRequest* m) { m->mutable_header()->mutable_request()->mutable_mesh()->mutable_file(); },
       "header.request.mesh: must be unset"},
      {[](v1::UploadRequest* m) { m->mutable_header()->set_total_size(0); }, "header.total_size: 0 must be at least 1"},
      {[](v1::UploadRequest* m) {
         m->mutable_header()->mutable_request()->mutable_load()->set_weld_relative_tolerance(-1);
       },
       "header.request.load.weld_relative_tolerance"},
      {[](v1::UploadRequest* m) {
         m->mutable_header()->mutable_request()->mutable_options()->set_cluster_method(
             static_cast<v1::ClusterMethod>(42));
       },
       "header.request.options.cluster_method"},
      {[](v1::UploadRequest* m) {
         m->mutable_header()->mutable_arrays()->set_vertices(1);
         m->mutable_header()->mutable_arrays()->set_faces(1);
       },
       "header.total_size: 10 bytes, but 1 vertices and 1 faces as arrays are 24 * #V + 12 * #F = 36 bytes"},
      {[](v1::UploadRequest* m) { m->mutable_header()->mutable_arrays()->set_faces(0); },
       "header.arrays.faces: 0 (the mesh has no triangle)"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.message_start);
    v1::UploadRequest header = FileHeader(bytes);
    c.edit(&header);
    ExpectRefused(Upload(header, {bytes}), absl::StatusCode::kInvalidArgument, c.message_start);
  }
}

TEST(UploadAssembly, TheHeaderComesFirstAndOnce) {
  const std::string bytes = RandomBytes(10, 8);
  UploadAssembly assembly(1 << 20, 0);
  v1::UploadRequest chunk = Chunk(bytes);
  ExpectRefused(assembly.Add(&chunk), absl::StatusCode::kInvalidArgument,
                "header: the first message of an upload must be the header");
  UploadAssembly twice(1 << 20, 0);
  v1::UploadRequest header = FileHeader(bytes);
  ASSERT_TRUE(twice.Add(&header).ok());
  v1::UploadRequest again = FileHeader(bytes);
  ExpectRefused(twice.Add(&again), absl::StatusCode::kInvalidArgument, "header: sent twice");
  UploadAssembly empty(1 << 20, 0);
  ExpectRefused(empty.Finish().status(), absl::StatusCode::kInvalidArgument,
                "header: the upload ended without a header");
}

}  // namespace
}  // namespace sp::testing
