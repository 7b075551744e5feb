// The server's documented flag spelling. Abseil flags are C identifiers (`max_message_mb`), while
// docs/DEPLOY.md, the usage line and every manifest (docker/Dockerfile, docker/compose.yaml,
// docker/k8s.yaml) spell them with hyphens (`--max-message-mb`). Both spellings are accepted: the
// flag names are rewritten to underscores before absl::ParseCommandLine sees them. Values are
// never touched, in either form (`--flag V` or `--flag=V`).
#ifndef SETUP_PLANNER_SERVER_FLAG_SPELLING_H_
#define SETUP_PLANNER_SERVER_FLAG_SPELLING_H_

#include <string>
#include <vector>

namespace sp::server {

// Returns `args` (argv[0] first) with every hyphen in the name part of a `-name`, `--name` or
// `--name=value` argument turned into an underscore. An argument that follows a flag written
// without `=` is left alone unless it starts with '-' itself; everything after a bare `--` is
// positional and kept as it is.
std::vector<std::string> UnderscoreFlagNames(const std::vector<std::string>& args);

}  // namespace sp::server

#endif  // SETUP_PLANNER_SERVER_FLAG_SPELLING_H_
