#include "server/upload_assembly.h"

#include <algorithm>
#include <cstring>
#include <limits>
#include <utility>

#include "absl/strings/str_cat.h"
#include "api/plan_convert.h"
#include "api/sha256.h"
#include "core/common/status_macros.h"

namespace sp::server {
namespace {

namespace v1 = ::setupplanner::v1;

// Bytes per vertex and per face of the arrays layout: 3 doubles, 3 uint32 indices.
constexpr int64_t kVertexBytes = 24;
constexpr int64_t kFaceBytes = 12;
// Most vertices or faces an arrays upload may announce: 3 values each must fit a repeated field.
constexpr int64_t kMaxElements = std::numeric_limits<int>::max() / 3;

absl::Status Prefixed(const char* prefix, const absl::Status& status) {
  if (status.ok()) return status;
  return absl::Status(status.code(), absl::StrCat(prefix, status.message()));
}

// Little-endian decoding that does not depend on the host's byte order.
uint64_t ReadLittleEndian(const unsigned char* p, int bytes) {
  uint64_t v = 0;
  for (int i = bytes - 1; i >= 0; --i) v = (v << 8) | p[i];
  return v;
}

v1::MeshArrays DecodeArrays(const std::string& bytes, int64_t vertices, int64_t faces) {
  v1::MeshArrays arrays;
  const auto* p = reinterpret_cast<const unsigned char*>(bytes.data());
  arrays.mutable_coordinates()->Reserve(static_cast<int>(3 * vertices));
  for (int64_t i = 0; i < 3 * vertices; ++i, p += 8) {
    const uint64_t word = ReadLittleEndian(p, 8);
    double value;
    static_assert(sizeof(value) == sizeof(word));
    std::memcpy(&value, &word, sizeof(value));
    arrays.add_coordinates(value);
  }
  arrays.mutable_indices()->Reserve(static_cast<int>(3 * faces));
  for (int64_t i = 0; i < 3 * faces; ++i, p += 4) {
    arrays.add_indices(static_cast<int64_t>(ReadLittleEndian(p, 4)));
  }
  return arrays;
}

}  // namespace

UploadAssembly::UploadAssembly(int64_t max_upload_bytes, int64_t max_faces)
    : max_upload_bytes_(max_upload_bytes), max_faces_(max_faces) {
  SP_CHECK(max_upload_bytes_ >= 1 && max_faces_ >= 0);
}

absl::Status UploadAssembly::Add(v1::UploadRequest* message) {
  switch (message->part_case()) {
    case v1::UploadRequest::kHeader:
      if (have_header_) return absl::InvalidArgumentError("header: sent twice (only the first message is a header)");
      return AddHeader(message->mutable_header());
    case v1::UploadRequest::kChunk:
      if (!have_header_) return absl::InvalidArgumentError("header: the first message of an upload must be the header");
      return AddChunk(message->mutable_chunk());
    default:
      return absl::InvalidArgumentError(absl::StrCat("chunk ", chunks_, ": a message with neither header nor chunk"));
  }
}

absl::Status UploadAssembly::AddHeader(v1::UploadHeader* header) {
  const int64_t total = header->total_size();
  if (total < 1) {
    return absl::InvalidArgumentError(absl::StrCat("header.total_size: ", total, " must be at least 1"));
  }
  if (total > max_upload_bytes_) {
    return absl::ResourceExhaustedError(absl::StrCat("header.total_size: ", total,
                                                     " bytes exceed this server's upload limit of ", max_upload_bytes_,
                                                     " bytes (--max-upload-mb)"));
  }
  if (static_cast<int64_t>(header->sha256().size()) != api::kSha256Bytes) {
    return absl::InvalidArgumentError(absl::StrCat("header.sha256: ", header->sha256().size(), " bytes, expected ",
                                                   api::kSha256Bytes, " (the raw SHA-256 digest)"));
  }
  if (header->request().has_mesh()) {
    return absl::InvalidArgumentError("header.request.mesh: must be unset (the mesh follows in chunks)");
  }
  // The options are checked now, so a bad option costs no upload.
  SP_RETURN_IF_ERROR(Prefixed("header.request.", api::LoadOptionsFromProto(header->request().load()).status()));
  SP_RETURN_IF_ERROR(Prefixed(
      "header.request.", api::PlanOptionsFromProto(header->request().tool(), header->request().options()).status()));
  switch (header->layout_case()) {
    case v1::UploadHeader::kFile:
      SP_RETURN_IF_ERROR(api::MeshFormatFromProto(header->file().format(), "header.file.format").status());
      if (!header->file().data().empty()) {
        return absl::InvalidArgumentError("header.file.data: must be empty (the bytes follow in chunks)");
      }
      break;
    case v1::UploadHeader::kArrays: {
      const int64_t vertices = header->arrays().vertices();
      const int64_t faces = header->arrays().faces();
      if (faces < 1) {
        return absl::InvalidArgumentError(absl::StrCat("header.arrays.faces: ", faces, " (the mesh has no triangle)"));
      }
      if (max_faces_ > 0 && faces > max_faces_) {
        return absl::ResourceExhaustedError(absl::StrCat(
            "header.arrays.faces: ", faces, " faces exceed this server's limit of ", max_faces_, " (--max-faces)"));
      }
      // The decoded arrays are repeated fields, whose sizes are ints; both bounds also keep the
      // size computation far from overflow.
      if (vertices < 0 || vertices > kMaxElements) {
        return absl::InvalidArgumentError(
            absl::StrCat("header.arrays.vertices: ", vertices, " is outside 0 .. ", kMaxElements));
      }
      if (faces > kMaxElements || vertices * kVertexBytes + faces * kFaceBytes != total) {
        return absl::InvalidArgumentError(absl::StrCat(
            "header.total_size: ", total, " bytes, but ", vertices, " vertices and ", faces,
            " faces as arrays are 24 * #V + 12 * #F = ", vertices * kVertexBytes + faces * kFaceBytes, " bytes"));
      }
      break;
    }
    default:
      return absl::InvalidArgumentError("header: neither file nor arrays is set");
  }
  header_ = std::move(*header);
  have_header_ = true;
  // Reserve what is announced only up to a modest bound: a header alone must not claim memory.
  bytes_.reserve(static_cast<size_t>(std::min<int64_t>(total, int64_t{64} << 20)));
  return absl::OkStatus();
}

absl::Status UploadAssembly::AddChunk(std::string* chunk) {
  const int64_t size = static_cast<int64_t>(chunk->size());
  if (size == 0) return absl::InvalidArgumentError(absl::StrCat("chunk ", chunks_, ": empty"));
  if (size > kMaxChunkBytes) {
    return absl::InvalidArgumentError(
        absl::StrCat("chunk ", chunks_, ": ", size, " bytes, more than the 1 MiB (1048576 bytes) a chunk may carry"));
  }
  if (chunks_ > 0 && last_chunk_bytes_ < kMinChunkBytes) {
    return absl::InvalidArgumentError(absl::StrCat("chunk ", chunks_ - 1, ": ", last_chunk_bytes_,
                                                   " bytes, fewer than 64 KiB (65536 bytes), but it was not the "
                                                   "last chunk"));
  }
  if (received() + size > header_.total_size()) {
    return absl::InvalidArgumentError(absl::StrCat("header.total_size: the chunks exceed the announced ",
                                                   header_.total_size(), " bytes (chunk ", chunks_, " would make ",
                                                   received() + size, ")"));
  }
  bytes_.append(*chunk);
  chunk->clear();
  chunk->shrink_to_fit();
  last_chunk_bytes_ = size;
  ++chunks_;
  return absl::OkStatus();
}

absl::StatusOr<v1::PlanRequest> UploadAssembly::Finish() {
  if (!have_header_) return absl::InvalidArgumentError("header: the upload ended without a header");
  if (received() != header_.total_size()) {
    return absl::InvalidArgumentError(
        absl::StrCat("header.total_size: announced ", header_.total_size(), " bytes, received ", received()));
  }
  api::Sha256 digest;
  digest.Update(bytes_);
  const std::string actual = digest.Finish();
  if (actual != header_.sha256()) {
    return absl::InvalidArgumentError(absl::StrCat("header.sha256: the chunks' SHA-256 is ", api::ToHex(actual),
                                                   ", the header says ", api::ToHex(header_.sha256())));
  }
  v1::PlanRequest request = std::move(*header_.mutable_request());
  if (header_.has_file()) {
    v1::MeshFile* file = request.mutable_mesh()->mutable_file();
    file->set_format(header_.file().format());
    file->set_name(header_.file().name());
    file->set_data(std::move(bytes_));
  } else {
    *request.mutable_mesh()->mutable_arrays() =
        DecodeArrays(bytes_, header_.arrays().vertices(), header_.arrays().faces());
  }
  bytes_.clear();
  bytes_.shrink_to_fit();
  return request;
}

}  // namespace sp::server
