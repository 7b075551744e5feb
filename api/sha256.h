// SHA-256 (FIPS 180-4) of an upload's bytes: the client digests what it streams (UploadPlan's
// header.sha256) and the server checks what it received. OpenSSL stays inside api/sha256.cc.
#ifndef SETUP_PLANNER_API_SHA256_H_
#define SETUP_PLANNER_API_SHA256_H_

#include <memory>
#include <string>

#include "absl/strings/string_view.h"

namespace sp::api {

inline constexpr int kSha256Bytes = 32;

// Incremental digest: Update with the bytes in order, then Finish once.
class Sha256 {
 public:
  Sha256();
  ~Sha256();
  Sha256(const Sha256&) = delete;
  Sha256& operator=(const Sha256&) = delete;

  void Update(absl::string_view bytes);
  // The 32-byte digest (raw bytes, not hex). Further calls are a programming error.
  std::string Finish();

 private:
  struct Context;
  std::unique_ptr<Context> context_;
};

// Lower-case hex of raw bytes (for messages: "sha256 9f86d0...").
std::string ToHex(absl::string_view bytes);

}  // namespace sp::api

#endif  // SETUP_PLANNER_API_SHA256_H_
