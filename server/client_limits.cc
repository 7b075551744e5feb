#include "server/client_limits.h"

#include "absl/strings/str_cat.h"
#include "core/common/status_macros.h"

namespace sp::server {

ClientLimits::ClientLimits(int total, int per_client) : total_(total), per_client_(per_client) {
  SP_CHECK(per_client_ >= 1 && per_client_ <= total_);
}

absl::Status ClientLimits::TryAdmit(const std::string& client) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (admitted_ >= total_) {
    return absl::ResourceExhaustedError(
        absl::StrCat("the server is already running its maximum number of plans (--max-concurrent ", total_,
                     "); retry later or on another replica"));
  }
  if (client.empty()) {
    ++admitted_;
    return absl::OkStatus();
  }
  int& mine = by_client_[client];
  if (mine >= per_client_) {
    return absl::ResourceExhaustedError(absl::StrCat("client ", client, " already has ", mine,
                                                     " calls running, its limit (--max-concurrent-per-client ",
                                                     per_client_, "); retry when one has finished"));
  }
  ++mine;
  ++admitted_;
  return absl::OkStatus();
}

void ClientLimits::Release(const std::string& client) {
  std::lock_guard<std::mutex> lock(mutex_);
  SP_CHECK(admitted_ > 0);
  if (client.empty()) {
    --admitted_;
    return;
  }
  auto it = by_client_.find(client);
  SP_CHECK(it != by_client_.end() && it->second > 0);
  --admitted_;
  if (--it->second == 0) by_client_.erase(it);
}

int ClientLimits::admitted() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return admitted_;
}

}  // namespace sp::server
