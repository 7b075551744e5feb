// Bearer-token authentication and the per-method rights of setupplanner.v1.SetupPlanner
// (`--auth-tokens FILE`, docs/DEPLOY.md "Client authentication"). The file holds no token itself,
// only the SHA-256 of each one, so a copy of the file (a backup, a k8s Secret dump) lets nobody
// call the server. Clients send `authorization: Bearer TOKEN` in the call's metadata.
//
// File format, one token per line, `#` starts a comment:
//   NAME SHA256_HEX RIGHT[,RIGHT...]
// NAME ([A-Za-z0-9._@-], at most 64) is what the server's log lines and its per-client limit call
// the client; SHA256_HEX is the 64 hex digits of the token's SHA-256 (`printf %s TOKEN |
// sha256sum`); each RIGHT is `plan` (Plan, StreamPlan, UploadPlan), `mhp` (SolveMhp) or `all`.
// Revoking a token is deleting its line: the file is read again whenever it changes.
//
// No gRPC here: the metadata values arrive as strings, so the fuzz target for requests
// (fuzz/plan_request_fuzz_entry.cc) runs exactly this check.
#ifndef SETUP_PLANNER_SERVER_TOKEN_AUTH_H_
#define SETUP_PLANNER_SERVER_TOKEN_AUTH_H_

#include <cstdint>
#include <functional>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"

namespace sp::server {

// The metadata key clients put their token under (lower case, as HTTP/2 sends it).
inline constexpr char kAuthorizationKey[] = "authorization";

// The right a method needs: "plan" or "mhp". Unknown methods need "all".
std::string RightOf(absl::string_view method);

class TokenTable {
 public:
  struct Entry {
    std::string name;
    std::vector<std::string> rights;
  };

  // InvalidArgument naming `file_name`, the line and what is wrong with it (the token hash is
  // never repeated in a message).
  static absl::StatusOr<TokenTable> Parse(absl::string_view text, const std::string& file_name);

  // The name of the token the call presents. `authorization` holds every value of the call's
  // `authorization` metadata. UNAUTHENTICATED when there is none, more than one, it is not
  // `Bearer TOKEN`, or the token is unknown; PERMISSION_DENIED naming the token and the missing
  // right when the token may not call `method`. No message contains the token.
  absl::StatusOr<std::string> Authorize(const std::vector<absl::string_view>& authorization,
                                        absl::string_view method) const;

  size_t size() const { return by_hash_.size(); }

 private:
  // Lower-case hex SHA-256 of the token -> entry.
  std::map<std::string, Entry> by_hash_;
};

// A token file that is read again when it changes (its size, modification time or inode), checked
// at every call: a revoked token is refused from the next call on, without a restart. A file that
// turns unreadable or malformed refuses every call (never the old table: a failed revocation must
// not leave the token valid) and logs why once per change.
class TokenFile {
 public:
  // The file as it is now; InvalidArgument / NotFound naming the file when it cannot be used.
  static absl::StatusOr<TokenTable> Read(const std::string& path);

  // `path` must have been checked with Read; `log` receives reload messages.
  TokenFile(std::string path, std::function<void(const std::string&)> log);

  // TokenTable::Authorize against the file's current contents.
  absl::StatusOr<std::string> Authorize(const std::vector<absl::string_view>& authorization, absl::string_view method);

 private:
  struct Stamp {
    int64_t size = -1;
    int64_t mtime_ns = -1;
    uint64_t inode = 0;
    bool operator==(const Stamp& o) const { return size == o.size && mtime_ns == o.mtime_ns && inode == o.inode; }
  };
  void ReloadIfChanged();

  const std::string path_;
  const std::function<void(const std::string&)> log_;
  std::mutex mutex_;
  bool loaded_ = false;
  Stamp stamp_;
  absl::StatusOr<TokenTable> table_;
};

}  // namespace sp::server

#endif  // SETUP_PLANNER_SERVER_TOKEN_AUTH_H_
