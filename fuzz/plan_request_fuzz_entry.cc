#include <string>

#include "api/plan_convert.h"
#include "core/common/status_macros.h"
#include "core/plan/plan_setups.h"
#include "fuzz/fuzz_entry_points.h"

namespace sp::fuzz {
namespace {

// Small enough that a fuzz input never makes a large mesh; the server's default is 5,000,000.
constexpr int64_t kMaxFaces = 100000;

}  // namespace

void FuzzPlanRequest(const uint8_t* data, size_t size) {
  api::v1::PlanRequest request;
  if (!request.ParseFromArray(data, static_cast<int>(size))) return;
  // The same order as server::PlanRequest (server/plan_request.cc).
  const int64_t announced = api::RequestFaceCount(request.mesh());
  absl::StatusOr<LoadOptions> load = api::LoadOptionsFromProto(request.load());
  if (!load.ok()) return;
  absl::StatusOr<PlanOptions> options = api::PlanOptionsFromProto(request.tool(), request.options());
  if (!options.ok()) return;
  absl::StatusOr<LoadedMesh> mesh = api::LoadRequestMesh(request.mesh(), *load, kMaxFaces);
  if (!mesh.ok()) {
    SP_CHECK(mesh.status().code() == absl::StatusCode::kInvalidArgument);
    return;
  }
  SP_CHECK(announced < 0 || announced == static_cast<int64_t>(mesh->mesh.faces.size()));
  SP_CHECK(static_cast<int64_t>(mesh->mesh.faces.size()) <= kMaxFaces);
  const absl::Status valid = ValidatePlanOptions(*options, *mesh);
  SP_CHECK(valid.ok() || valid.code() == absl::StatusCode::kInvalidArgument);
}

}  // namespace sp::fuzz
