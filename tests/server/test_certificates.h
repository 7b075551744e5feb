// Certificates made at test time with the openssl command line (Debian's `openssl`, installed by
// scripts/install-deps.sh): a fresh CA per test, leaf certificates for 127.0.0.1 / localhost or
// for a client, valid two days, so no committed key can expire or leak. P-256 keys: fast to make.
#ifndef SETUP_PLANNER_TESTS_SERVER_TEST_CERTIFICATES_H_
#define SETUP_PLANNER_TESTS_SERVER_TEST_CERTIFICATES_H_

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "absl/strings/str_cat.h"
#include "gtest/gtest.h"

namespace sp::testing {

// A temporary folder, removed with the object.
class TempDir {
 public:
  TempDir() {
    std::string pattern = (std::filesystem::temp_directory_path() / "sp-test-XXXXXX").string();
    path_ = ::mkdtemp(pattern.data()) != nullptr ? pattern : "";
    EXPECT_FALSE(path_.empty());
  }
  ~TempDir() { std::filesystem::remove_all(path_); }
  std::string File(const std::string& name) const { return path_ + "/" + name; }

 private:
  std::string path_;
};

inline void WriteFile(const std::string& path, const std::string& text) {
  // Written beside and renamed over, as an operator or a secret mount replaces a file: a reader
  // never sees half of it.
  const std::string temporary = path + ".new";
  {
    std::ofstream out(temporary, std::ios::binary);
    out << text;
  }
  std::filesystem::rename(temporary, path);
}

inline std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// Runs `command` through the shell; false (and a test failure naming it) when it fails.
inline bool Run(const std::string& command) {
  const int status = std::system(command.c_str());
  EXPECT_EQ(status, 0) << command;
  return status == 0;
}

struct KeyPair {
  std::string cert;  // PEM file paths
  std::string key;
};

// A CA in `dir` named `name` (files NAME.crt, NAME.key).
inline KeyPair MakeCa(const TempDir& dir, const std::string& name) {
  KeyPair ca{dir.File(name + ".crt"), dir.File(name + ".key")};
  Run(absl::StrCat("openssl req -x509 -newkey ec -pkeyopt ec_paramgen_curve:prime256v1 -nodes -days 2 -keyout '",
                   ca.key, "' -out '", ca.cert, "' -subj '/CN=", name,
                   "' -addext basicConstraints=critical,CA:TRUE -addext keyUsage=critical,keyCertSign,cRLSign "
                   "2>/dev/null"));
  return ca;
}

// A certificate signed by `ca` for subject CN=`common_name`: a server certificate for 127.0.0.1
// and localhost, or a client certificate. Files NAME.crt and NAME.key in `dir`.
inline KeyPair IssueCertificate(const TempDir& dir, const KeyPair& ca, const std::string& name,
                                const std::string& common_name, bool server) {
  KeyPair leaf{dir.File(name + ".crt"), dir.File(name + ".key")};
  const std::string extensions = dir.File(name + ".ext");
  WriteFile(extensions, server ? "subjectAltName=DNS:localhost,IP:127.0.0.1\nextendedKeyUsage=serverAuth\n"
                               : "extendedKeyUsage=clientAuth\n");
  const std::string request = dir.File(name + ".csr");
  Run(absl::StrCat("openssl req -newkey ec -pkeyopt ec_paramgen_curve:prime256v1 -nodes -keyout '", leaf.key,
                   "' -out '", request, "' -subj '/CN=", common_name, "/O=Test Shop' 2>/dev/null"));
  Run(absl::StrCat("openssl x509 -req -days 2 -in '", request, "' -CA '", ca.cert, "' -CAkey '", ca.key,
                   "' -CAcreateserial -out '", leaf.cert, "' -extfile '", extensions, "' 2>/dev/null"));
  return leaf;
}

}  // namespace sp::testing

#endif  // SETUP_PLANNER_TESTS_SERVER_TEST_CERTIFICATES_H_
