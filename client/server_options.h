// The options every command that talks to a server shares (--server, --tls-ca, --tls-cert,
// --tls-key, --token-file), parsed and validated in one place into a ServerConnection
// (client/server_connection.h).
#ifndef SETUP_PLANNER_CLIENT_SERVER_OPTIONS_H_
#define SETUP_PLANNER_CLIENT_SERVER_OPTIONS_H_

#include <set>
#include <string>

#include "absl/status/statusor.h"
#include "client/args.h"
#include "client/server_connection.h"

namespace sp::cli {

// Names to add to a command's OptionSpec.
const std::set<std::string>& ServerOptionsWithValue();  // server, tls-ca, tls-cert, tls-key, token-file

// The connection the options name (address "" when --server is absent). InvalidArgument naming
// the option when a TLS or token option comes without --server, or --tls-cert without --tls-key
// (or the reverse). The files are read when the call is made.
absl::StatusOr<ServerConnection> ParseServerConnection(const Args& args);

}  // namespace sp::cli

#endif  // SETUP_PLANNER_CLIENT_SERVER_OPTIONS_H_
