// ReadStep, Read3mf and Write3mf for every program: open setup-planner-cad.so on the first call
// and call the real reader through its table (cad_plugin.h).
#include "core/cad/cad_plugin.h"
#include "core/common/status_macros.h"
#include "core/plugin/plugin_loader.h"

namespace sp {
namespace {

absl::StatusOr<const CadPluginTable*> CadPlugin() {
  return PluginTable<CadPluginTable>(kCadPluginFile, kCadPluginEntry, "STEP and 3MF files");
}

}  // namespace

absl::StatusOr<CadTessellation> ReadStep(absl::string_view bytes, const std::string& source_name,
                                         const StepOptions& options, const StopToken& stop) {
  SP_ASSIGN_OR_RETURN(const CadPluginTable* plugin, CadPlugin());
  return plugin->read_step(bytes, source_name, options, stop);
}

absl::StatusOr<CadTessellation> Read3mf(absl::string_view bytes, const std::string& source_name,
                                        const ReadLimits& limits) {
  SP_ASSIGN_OR_RETURN(const CadPluginTable* plugin, CadPlugin());
  return plugin->read_3mf(bytes, source_name, limits);
}

absl::StatusOr<std::string> Write3mf(const ThreeMfModel& model) {
  SP_ASSIGN_OR_RETURN(const CadPluginTable* plugin, CadPlugin());
  return plugin->write_3mf(model);
}

}  // namespace sp
