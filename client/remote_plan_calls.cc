// PlanViaServer and QueryHealth for the CLI: open setup-planner-remote.so on the first call and
// call the gRPC client through its table (remote_plugin.h).
#include "client/remote_plan.h"
#include "client/remote_plugin.h"
#include "core/common/status_macros.h"
#include "core/plugin/plugin_loader.h"

namespace sp::cli {
namespace {

absl::StatusOr<const RemotePluginTable*> RemotePlugin() {
  return PluginTable<RemotePluginTable>(kRemotePluginFile, kRemotePluginEntry, "talking to a server");
}

}  // namespace

absl::StatusOr<SetupPlan> PlanViaServer(const ServerConnection& server, const std::string& mesh_path,
                                        const PartLoadOptions& load, const PlanOptions& options, Progress* progress,
                                        double timeout_seconds, std::vector<CadFaceResult>* cad_faces,
                                        PartSource* source) {
  SP_ASSIGN_OR_RETURN(const RemotePluginTable* plugin, RemotePlugin());
  return plugin->plan_via_server(server, mesh_path, load, options, progress, timeout_seconds, cad_faces, source);
}

absl::StatusOr<std::string> QueryHealth(const ServerConnection& server, const std::string& service,
                                        double timeout_seconds) {
  SP_ASSIGN_OR_RETURN(const RemotePluginTable* plugin, RemotePlugin());
  return plugin->query_health(server, service, timeout_seconds);
}

}  // namespace sp::cli
