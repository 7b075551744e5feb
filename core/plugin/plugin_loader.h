// Plugins: shared objects built with the program that hold what few runs need (the CAD readers
// with OpenCASCADE and lib3mf; the gRPC client). A process opens one the first time it calls into
// it, so `setup-planner plan part.stl` never maps those libraries: they would cost it about 20 MB
// of resident memory and their start-up work (docs/PERFORMANCE.md, "The CLI's start").
#ifndef SETUP_PLANNER_CORE_PLUGIN_PLUGIN_LOADER_H_
#define SETUP_PLANNER_CORE_PLUGIN_PLUGIN_LOADER_H_

#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/str_cat.h"

namespace sp {

// Where plugins are looked for, in this order: <the executable's folder>/../lib/setup-planner (an
// installed program, the container, and a build tree, whose programs sit one folder deep), then
// the build tree's own plugin folder (test and benchmark programs deeper in the build tree).
std::vector<std::string> PluginFolders();

// The address of `entry` (an extern "C" function without arguments) in plugin `file`, opened
// once per process and never closed. The entry's address is cached per (file, entry).
// Errors: Internal naming every path tried and the loader's reason ("needed for `purpose`").
absl::StatusOr<void*> PluginEntry(const std::string& file, const std::string& entry, const std::string& purpose);

// The table a plugin's `entry` returns (a `const Table* entry()` whose table starts with its own
// size), checked against this build's layout. Errors: PluginEntry's, and Internal for a plugin
// from a build with another layout.
template <typename Table>
absl::StatusOr<const Table*> PluginTable(const std::string& file, const std::string& entry,
                                         const std::string& purpose) {
  absl::StatusOr<void*> address = PluginEntry(file, entry, purpose);
  if (!address.ok()) return address.status();
  const Table* table = reinterpret_cast<const Table* (*)()>(*address)();
  if (table == nullptr || table->size != sizeof(Table)) {
    return absl::InternalError(
        absl::StrCat("the plugin ", file, " belongs to another build of setup-planner (table layout)"));
  }
  return table;
}

}  // namespace sp

#endif  // SETUP_PLANNER_CORE_PLUGIN_PLUGIN_LOADER_H_
