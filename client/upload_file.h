// A mesh file as UploadPlan sends it (proto/setupplanner/v1/setup_planner.proto, UploadHeader):
// its size and SHA-256 from a first pass, then its bytes in chunks of kUploadChunkBytes from a
// second, so no more than one chunk of the file is in memory at once. The file is never parsed
// here: the server reads it.
#ifndef SETUP_PLANNER_CLIENT_UPLOAD_FILE_H_
#define SETUP_PLANNER_CLIENT_UPLOAD_FILE_H_

#include <cstdint>
#include <fstream>
#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"

namespace sp::cli {

// 1 MiB: the largest chunk the protocol allows (and so the fewest messages).
inline constexpr int64_t kUploadChunkBytes = int64_t{1} << 20;

class UploadFile {
 public:
  // Reads the whole file once for its size and digest. NotFound for a missing file,
  // InvalidArgument naming the path when it cannot be read, is not a regular file or is empty.
  static absl::StatusOr<UploadFile> Open(const std::string& path);

  int64_t size() const { return size_; }
  // The 32 raw bytes of the SHA-256.
  const std::string& sha256() const { return sha256_; }

  // The next chunk (at most kUploadChunkBytes) into `chunk`; false at the end. InvalidArgument
  // when the file changed size since Open.
  absl::StatusOr<bool> Next(std::string* chunk);

 private:
  UploadFile() = default;
  std::string path_;
  std::ifstream in_;
  int64_t size_ = 0;
  int64_t sent_ = 0;
  std::string sha256_;
};

}  // namespace sp::cli

#endif  // SETUP_PLANNER_CLIENT_UPLOAD_FILE_H_
