// How a program reads a file its user gave on the command line (the CLI, the bench tools), as
// against an upload nobody vouches for (the server's limits, server/service_options.h).
#ifndef SETUP_PLANNER_APP_USERS_FILE_H_
#define SETUP_PLANNER_APP_USERS_FILE_H_

#include "core/cad/load_part.h"

namespace sp::app {

// STEP is read in the worker process without time or memory limits: the user's own file may be
// large, and a file that crashes OpenCASCADE 7.6.3 (a one-character typo in a point can) is still
// an error message, not a crash.
PartLoadOptions UsersOwnFileOptions();

}  // namespace sp::app

#endif  // SETUP_PLANNER_APP_USERS_FILE_H_
