// Admission of calls under two limits: --max-concurrent for the whole server and
// --max-concurrent-per-client for each identified client (a token's name or a client
// certificate's subject), so one client cannot hold every worker while others wait. Calls that
// identify nobody (no token, no client certificate) share the server's limit only: a peer address
// names a NAT gateway or a proxy as often as a client. Used by the reactors (server/call_reactors.h) before a call
// takes a worker.
#ifndef SETUP_PLANNER_SERVER_CLIENT_LIMITS_H_
#define SETUP_PLANNER_SERVER_CLIENT_LIMITS_H_

#include <map>
#include <mutex>
#include <string>

#include "absl/status/status.h"

namespace sp::server {

class ClientLimits {
 public:
  // 1 <= per_client <= total.
  ClientLimits(int total, int per_client);

  // OK and counted, or RESOURCE_EXHAUSTED naming the limit that is full (and, for the client's
  // own limit, the client). `client` "" is anonymous: only the server's limit applies. Every OK is paired with exactly
  // one Release of the same client.
  absl::Status TryAdmit(const std::string& client);
  void Release(const std::string& client);

  int admitted() const;
  int total() const { return total_; }
  int per_client() const { return per_client_; }

 private:
  const int total_;
  const int per_client_;
  mutable std::mutex mutex_;
  int admitted_ = 0;
  std::map<std::string, int> by_client_;  // only clients with calls admitted
};

}  // namespace sp::server

#endif  // SETUP_PLANNER_SERVER_CLIENT_LIMITS_H_
