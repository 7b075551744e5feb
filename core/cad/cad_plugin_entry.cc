// The one exported symbol of setup-planner-cad.so (cad_plugin.h). The plugin is built with hidden
// visibility, so its ReadStep, Read3mf and Write3mf are the real readers and never clash with the
// forwarders of the same names in the program that opens it.
#include "core/cad/cad_plugin.h"

extern "C" SP_PLUGIN_EXPORT const sp::CadPluginTable* sp_cad_plugin_v1() {
  static const sp::CadPluginTable table = {sizeof(sp::CadPluginTable), &sp::ReadStep, &sp::Read3mf, &sp::Write3mf};
  return &table;
}
