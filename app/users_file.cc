#include "app/users_file.h"

namespace sp::app {

PartLoadOptions UsersOwnFileOptions() {
  PartLoadOptions o;
  o.step_worker.seconds = 0;
  o.step_worker.memory_mb = 0;
  return o;
}

}  // namespace sp::app
