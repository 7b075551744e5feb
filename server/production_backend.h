// The production binding of the service's PlannerBackend: ValidatePlanOptions and PlanSetups of
// core/plan (the whole pipeline of Tang & Liu 2005, §3-6), and the MHP solver of core/mhp
// (§4) with its proto conversion.
#ifndef SETUP_PLANNER_SERVER_PRODUCTION_BACKEND_H_
#define SETUP_PLANNER_SERVER_PRODUCTION_BACKEND_H_

#include "server/service_options.h"

namespace sp::server {

PlannerBackend ProductionBackend();

}  // namespace sp::server

#endif  // SETUP_PLANNER_SERVER_PRODUCTION_BACKEND_H_
