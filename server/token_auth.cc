#include "server/token_auth.h"

#include <sys/stat.h>

#include <algorithm>
#include <fstream>
#include <sstream>
#include <utility>

#include "absl/strings/ascii.h"
#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"
#include "api/sha256.h"

namespace sp::server {
namespace {

constexpr size_t kMaxNameLength = 64;
constexpr char kBearer[] = "Bearer ";

bool IsNameCharacter(char c) { return absl::ascii_isalnum(c) || c == '.' || c == '_' || c == '@' || c == '-'; }

bool IsLowerHex(absl::string_view s) {
  return std::all_of(s.begin(), s.end(), [](char c) { return absl::ascii_isdigit(c) || (c >= 'a' && c <= 'f'); });
}

std::string HashOf(absl::string_view token) {
  api::Sha256 digest;
  digest.Update(token);
  return api::ToHex(digest.Finish());
}

}  // namespace

std::string RightOf(absl::string_view method) {
  if (method == "Plan" || method == "StreamPlan" || method == "UploadPlan") return "plan";
  if (method == "SolveMhp") return "mhp";
  return "all";
}

absl::StatusOr<TokenTable> TokenTable::Parse(absl::string_view text, const std::string& file_name) {
  TokenTable table;
  std::map<std::string, int> line_of_name;
  int line_number = 0;
  for (absl::string_view line : absl::StrSplit(text, '\n')) {
    ++line_number;
    if (const size_t hash = line.find('#'); hash != absl::string_view::npos) line = line.substr(0, hash);
    const std::vector<absl::string_view> fields = absl::StrSplit(line, absl::ByAnyChar(" \t\r"), absl::SkipEmpty());
    if (fields.empty()) continue;
    const std::string where = absl::StrCat(file_name, ": line ", line_number, ": ");
    if (fields.size() != 3) {
      return absl::InvalidArgumentError(
          absl::StrCat(where, "expected NAME SHA256_HEX RIGHTS, found ", fields.size(), " fields"));
    }
    Entry entry;
    entry.name = std::string(fields[0]);
    if (entry.name.size() > kMaxNameLength || !std::all_of(entry.name.begin(), entry.name.end(), IsNameCharacter)) {
      return absl::InvalidArgumentError(absl::StrCat(where, "name '", entry.name.substr(0, kMaxNameLength),
                                                     "' must be 1 to 64 of A-Z a-z 0-9 . _ @ -"));
    }
    if (auto [it, inserted] = line_of_name.emplace(entry.name, line_number); !inserted) {
      return absl::InvalidArgumentError(
          absl::StrCat(where, "name '", entry.name, "' is already used on line ", it->second));
    }
    const std::string hash = absl::AsciiStrToLower(fields[1]);
    if (hash.size() != 2 * api::kSha256Bytes || !IsLowerHex(hash)) {
      return absl::InvalidArgumentError(absl::StrCat(where, "the second field of '", entry.name,
                                                     "' must be 64 hex digits (the token's SHA-256), not the token"));
    }
    for (absl::string_view right : absl::StrSplit(fields[2], ',')) {
      if (right != "plan" && right != "mhp" && right != "all") {
        return absl::InvalidArgumentError(
            absl::StrCat(where, "right '", right, "' of '", entry.name, "' (expected plan, mhp or all)"));
      }
      entry.rights.emplace_back(right);
    }
    if (table.by_hash_.count(hash)) {
      return absl::InvalidArgumentError(
          absl::StrCat(where, "'", entry.name, "' has the same token as '", table.by_hash_.at(hash).name, "'"));
    }
    table.by_hash_.emplace(hash, std::move(entry));
  }
  return table;
}

absl::StatusOr<std::string> TokenTable::Authorize(const std::vector<absl::string_view>& authorization,
                                                  absl::string_view method) const {
  if (authorization.empty()) {
    return absl::UnauthenticatedError(
        "this server needs a token: send it as the call's metadata 'authorization: Bearer TOKEN'");
  }
  if (authorization.size() > 1) {
    return absl::UnauthenticatedError("the call carries more than one 'authorization' metadata value");
  }
  const absl::string_view value = authorization.front();
  if (!absl::StartsWith(value, kBearer) || value.size() == sizeof(kBearer) - 1) {
    return absl::UnauthenticatedError("the 'authorization' metadata must be 'Bearer TOKEN'");
  }
  const auto it = by_hash_.find(HashOf(value.substr(sizeof(kBearer) - 1)));
  if (it == by_hash_.end()) return absl::UnauthenticatedError("the token is not known to this server (or revoked)");
  const Entry& entry = it->second;
  const std::string right = RightOf(method);
  for (const std::string& granted : entry.rights) {
    if (granted == "all" || granted == right) return entry.name;
  }
  return absl::PermissionDeniedError(absl::StrCat("token '", entry.name, "' may not call ", method,
                                                  ": it needs the right '", right, "' (it has ",
                                                  absl::StrJoin(entry.rights, ","), ")"));
}

absl::StatusOr<TokenTable> TokenFile::Read(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return absl::NotFoundError(absl::StrCat("--auth-tokens: cannot read ", path));
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) return absl::NotFoundError(absl::StrCat("--auth-tokens: cannot read ", path));
  return TokenTable::Parse(text.str(), path);
}

TokenFile::TokenFile(std::string path, std::function<void(const std::string&)> log)
    : path_(std::move(path)), log_(std::move(log)), table_(absl::UnknownError("not read yet")) {}

absl::StatusOr<std::string> TokenFile::Authorize(const std::vector<absl::string_view>& authorization,
                                                 absl::string_view method) {
  std::lock_guard<std::mutex> lock(mutex_);
  ReloadIfChanged();
  if (!table_.ok()) {
    return absl::UnauthenticatedError("the server cannot read its token file; its administrator is told why");
  }
  return table_->Authorize(authorization, method);
}

void TokenFile::ReloadIfChanged() {
  struct stat info {};
  Stamp now;
  if (::stat(path_.c_str(), &info) == 0) {
    now.size = info.st_size;
    now.mtime_ns = int64_t{info.st_mtim.tv_sec} * 1'000'000'000 + info.st_mtim.tv_nsec;
    now.inode = info.st_ino;
  }
  if (loaded_ && now == stamp_) return;
  // The stamp is taken before the read: a file still being written changes again and is read again.
  const bool first = !loaded_;
  loaded_ = true;
  stamp_ = now;
  table_ = Read(path_);
  if (table_.ok()) {
    if (!first) log_(absl::StrCat("token file ", path_, " read again: ", table_->size(), " tokens"));
  } else {
    log_(absl::StrCat("token file refused, every call is UNAUTHENTICATED until it is fixed: ",
                      table_.status().message()));
  }
}

}  // namespace sp::server
