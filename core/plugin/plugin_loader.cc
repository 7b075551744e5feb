#include "core/plugin/plugin_loader.h"

#include <dlfcn.h>
#include <unistd.h>

#include <climits>
#include <map>
#include <mutex>
#include <utility>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"

namespace sp {
namespace {

std::string ExecutableFolder() {
  char path[PATH_MAX];
  const ssize_t n = ::readlink("/proc/self/exe", path, sizeof(path) - 1);
  if (n <= 0) return "";
  const std::string exe(path, static_cast<size_t>(n));
  const size_t slash = exe.rfind('/');
  return slash == std::string::npos ? "" : exe.substr(0, slash);
}

}  // namespace

std::vector<std::string> PluginFolders() {
  std::vector<std::string> folders;
  if (const std::string exe = ExecutableFolder(); !exe.empty()) folders.push_back(exe + "/../lib/setup-planner");
  folders.push_back(SP_PLUGIN_BUILD_DIR);
  return folders;
}

absl::StatusOr<void*> PluginEntry(const std::string& file, const std::string& entry, const std::string& purpose) {
  static std::mutex mutex;
  static std::map<std::pair<std::string, std::string>, void*> opened;
  std::lock_guard<std::mutex> lock(mutex);
  if (auto it = opened.find({file, entry}); it != opened.end()) return it->second;
  std::vector<std::string> tried;
  for (const std::string& folder : PluginFolders()) {
    const std::string path = folder + "/" + file;
    if (::access(path.c_str(), F_OK) != 0) {
      tried.push_back(absl::StrCat(path, ": no such file"));
      continue;
    }
    // RTLD_LOCAL: the plugin's copies of shared code never stand in for the program's.
    void* handle = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (handle == nullptr) {
      const char* why = ::dlerror();
      tried.push_back(why != nullptr ? why : path + ": cannot be loaded");
      continue;
    }
    void* address = ::dlsym(handle, entry.c_str());
    if (address == nullptr) {
      tried.push_back(absl::StrCat(path, ": has no entry ", entry));
      continue;
    }
    opened[{file, entry}] = address;
    return address;
  }
  return absl::InternalError(absl::StrCat("the plugin ", file, " (needed for ", purpose,
                                          ") is missing or broken: ", absl::StrJoin(tried, "; ")));
}

}  // namespace sp
