#include "api/sha256.h"

#include <openssl/evp.h>

#include "core/common/status_macros.h"

namespace sp::api {

// OpenSSL 3 deprecates SHA256_Init and friends; the EVP interface is the supported one
// (EVP_DigestInit_ex(3)).
struct Sha256::Context {
  EVP_MD_CTX* md = nullptr;
  bool finished = false;
};

Sha256::Sha256() : context_(std::make_unique<Context>()) {
  context_->md = EVP_MD_CTX_new();
  SP_CHECK(context_->md != nullptr && EVP_DigestInit_ex(context_->md, EVP_sha256(), nullptr) == 1);
}

Sha256::~Sha256() { EVP_MD_CTX_free(context_->md); }

void Sha256::Update(absl::string_view bytes) {
  SP_CHECK(!context_->finished);
  SP_CHECK(EVP_DigestUpdate(context_->md, bytes.data(), bytes.size()) == 1);
}

std::string Sha256::Finish() {
  SP_CHECK(!context_->finished);
  context_->finished = true;
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned int length = 0;
  SP_CHECK(EVP_DigestFinal_ex(context_->md, digest, &length) == 1 && length == kSha256Bytes);
  return std::string(reinterpret_cast<const char*>(digest), length);
}

std::string ToHex(absl::string_view bytes) {
  static constexpr char kDigits[] = "0123456789abcdef";
  std::string out;
  out.reserve(2 * bytes.size());
  for (unsigned char c : bytes) {
    out.push_back(kDigits[c >> 4]);
    out.push_back(kDigits[c & 15]);
  }
  return out;
}

}  // namespace sp::api
