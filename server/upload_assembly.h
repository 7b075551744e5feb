// Puts an UploadPlan stream back together (proto/setupplanner/v1/setup_planner.proto, UploadHeader):
// checks the header at once (sizes against the server's limits before any chunk is buffered),
// each chunk as it arrives (size bounds, never past the announced total), and at the end the total
// and the SHA-256; then hands back the ordinary PlanRequest the header and the bytes describe, so
// an upload is planned exactly as StreamPlan plans the same request. No gRPC here: the reactor
// (server/call_reactors.cc) feeds it messages.
#ifndef SETUP_PLANNER_SERVER_UPLOAD_ASSEMBLY_H_
#define SETUP_PLANNER_SERVER_UPLOAD_ASSEMBLY_H_

#include <cstdint>
#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "setupplanner/v1/setup_planner.pb.h"

namespace sp::server {

// Chunk bounds of the protocol: 64 KiB .. 1 MiB, only the last chunk may be shorter.
inline constexpr int64_t kMinChunkBytes = int64_t{64} << 10;
inline constexpr int64_t kMaxChunkBytes = int64_t{1} << 20;

class UploadAssembly {
 public:
  // `max_upload_bytes` >= 1; `max_faces` 0 = no limit.
  UploadAssembly(int64_t max_upload_bytes, int64_t max_faces);

  // Each message in arrival order (the header first). Moves the chunk's bytes out of `message`.
  // InvalidArgument naming the field ("header: ...", "header.total_size: ...", "chunk 3: ...");
  // ResourceExhausted for header.total_size over max_upload_bytes or header.arrays.faces over
  // max_faces. After an error the upload is void.
  absl::Status Add(setupplanner::v1::UploadRequest* message);

  // Once the client has closed its side: InvalidArgument naming "header.total_size" when bytes
  // are missing, "header.sha256" when the digest differs, "chunk ..." for an upload without a
  // header. Otherwise the header's request with the mesh (file bytes or decoded arrays).
  // Call once.
  absl::StatusOr<setupplanner::v1::PlanRequest> Finish();

  // Bytes buffered so far.
  int64_t received() const { return static_cast<int64_t>(bytes_.size()); }

 private:
  absl::Status AddHeader(setupplanner::v1::UploadHeader* header);
  absl::Status AddChunk(std::string* chunk);

  int64_t max_upload_bytes_;
  int64_t max_faces_;
  bool have_header_ = false;
  setupplanner::v1::UploadHeader header_;
  std::string bytes_;
  int64_t chunks_ = 0;
  int64_t last_chunk_bytes_ = 0;
};

}  // namespace sp::server

#endif  // SETUP_PLANNER_SERVER_UPLOAD_ASSEMBLY_H_
