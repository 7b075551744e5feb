// The CAD readers plugin (setup-planner-cad.so): ReadStep (OpenCASCADE), Read3mf and Write3mf
// (lib3mf) live in it, so only a process that reads or writes such a file maps those libraries
// (core/plugin/plugin_loader.h). The declarations in step_reader.h and threemf_io.h are the API;
// their definitions outside the plugin (cad_plugin_calls.cc) open it and call through this table.
#ifndef SETUP_PLANNER_CORE_CAD_CAD_PLUGIN_H_
#define SETUP_PLANNER_CORE_CAD_CAD_PLUGIN_H_

#include "core/cad/step_reader.h"
#include "core/cad/threemf_io.h"

namespace sp {

inline constexpr char kCadPluginFile[] = "setup-planner-cad.so";
inline constexpr char kCadPluginEntry[] = "sp_cad_plugin_v1";

// What the entry kCadPluginEntry returns (PluginTable, core/plugin/plugin_loader.h).
struct CadPluginTable {
  // sizeof(CadPluginTable) when built: a plugin from another build of a different layout is refused.
  size_t size;
  decltype(&ReadStep) read_step;
  decltype(&Read3mf) read_3mf;
  decltype(&Write3mf) write_3mf;
};

}  // namespace sp

#endif  // SETUP_PLANNER_CORE_CAD_CAD_PLUGIN_H_
