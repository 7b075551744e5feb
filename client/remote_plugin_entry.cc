// The one exported symbol of setup-planner-remote.so (remote_plugin.h).
#include "client/remote_plugin.h"

extern "C" SP_PLUGIN_EXPORT const sp::cli::RemotePluginTable* sp_remote_plugin_v2() {
  static const sp::cli::RemotePluginTable table = {
      sizeof(sp::cli::RemotePluginTable), &sp::cli::grpc_remote::PlanViaServer, &sp::cli::grpc_remote::QueryHealth};
  return &table;
}
