// The gRPC client plugin (setup-planner-remote.so): the table its one exported entry returns.
#ifndef SETUP_PLANNER_CLIENT_REMOTE_PLUGIN_H_
#define SETUP_PLANNER_CLIENT_REMOTE_PLUGIN_H_

#include <cstddef>

#include "client/grpc_remote.h"

namespace sp::cli {

inline constexpr char kRemotePluginFile[] = "setup-planner-remote.so";
inline constexpr char kRemotePluginEntry[] = "sp_remote_plugin_v2";

// What the entry kRemotePluginEntry returns (PluginTable, core/plugin/plugin_loader.h).
struct RemotePluginTable {
  // sizeof(RemotePluginTable) when built: a plugin of a different layout is refused.
  size_t size;
  decltype(&grpc_remote::PlanViaServer) plan_via_server;
  decltype(&grpc_remote::QueryHealth) query_health;
};

}  // namespace sp::cli

#endif  // SETUP_PLANNER_CLIENT_REMOTE_PLUGIN_H_
