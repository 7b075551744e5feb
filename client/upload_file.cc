#include "client/upload_file.h"

#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <utility>

#include "absl/strings/str_cat.h"
#include "api/sha256.h"

namespace sp::cli {

absl::StatusOr<UploadFile> UploadFile::Open(const std::string& path) {
  struct stat info;
  if (::stat(path.c_str(), &info) != 0) {
    if (errno == ENOENT) return absl::NotFoundError(absl::StrCat(path, ": no such file"));
    return absl::InvalidArgumentError(absl::StrCat(path, ": cannot open: ", std::strerror(errno)));
  }
  if (!S_ISREG(info.st_mode)) return absl::InvalidArgumentError(absl::StrCat(path, ": not a regular file"));
  if (info.st_size == 0) return absl::InvalidArgumentError(absl::StrCat(path, ": the file is empty"));
  UploadFile file;
  file.path_ = path;
  file.in_.open(path, std::ios::binary);
  if (!file.in_) return absl::InvalidArgumentError(absl::StrCat(path, ": cannot open: ", std::strerror(errno)));
  api::Sha256 digest;
  std::string buffer(static_cast<size_t>(kUploadChunkBytes), '\0');
  while (file.in_) {
    file.in_.read(buffer.data(), static_cast<std::streamsize>(buffer.size()));
    const std::streamsize got = file.in_.gcount();
    digest.Update(absl::string_view(buffer.data(), static_cast<size_t>(got)));
    file.size_ += got;
  }
  if (file.in_.bad()) return absl::InvalidArgumentError(absl::StrCat(path, ": read error"));
  file.sha256_ = digest.Finish();
  file.in_.clear();
  file.in_.seekg(0);
  return file;
}

absl::StatusOr<bool> UploadFile::Next(std::string* chunk) {
  chunk->resize(static_cast<size_t>(std::min(kUploadChunkBytes, size_ - sent_ + 1)));
  in_.read(chunk->data(), static_cast<std::streamsize>(chunk->size()));
  const int64_t got = static_cast<int64_t>(in_.gcount());
  chunk->resize(static_cast<size_t>(got));
  sent_ += got;
  if (sent_ > size_ || (got == 0 && sent_ < size_) || in_.bad()) {
    return absl::InvalidArgumentError(absl::StrCat(path_, ": the file changed while it was being sent"));
  }
  return got > 0;
}

}  // namespace sp::cli
