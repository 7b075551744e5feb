#include <algorithm>
#include <string>
#include <vector>

#include "api/plan_convert.h"
#include "api/sha256.h"
#include "core/common/status_macros.h"
#include "core/plan/plan_setups.h"
#include "fuzz/fuzz_entry_points.h"
#include "server/token_auth.h"

namespace sp::fuzz {
namespace {

// Small enough that a fuzz input never makes a large mesh; the server's default is 5,000,000.
constexpr int64_t kMaxFaces = 100000;

// The one token of the table: a planner that may only plan (not call SolveMhp).
constexpr char kToken[] = "fuzz-planner";

// Decodes as the server does, up to planning.
void DecodeRequest(const uint8_t* data, size_t size) {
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

// The credentials framing of fuzz_entry_points.h; returns where the request begins.
size_t SplitCredentials(const uint8_t* data, size_t size, std::vector<absl::string_view>* values) {
  if (size == 0) return 0;
  const int count = data[0];
  size_t at = 1;
  for (int i = 0; i < count && at + 2 <= size; ++i) {
    const size_t length = std::min<size_t>(data[at] | (size_t{data[at + 1]} << 8), size - at - 2);
    values->emplace_back(reinterpret_cast<const char*>(data + at + 2), length);
    at += 2 + length;
  }
  return std::min(at, size);
}

void FuzzCallCredentials(const uint8_t* data, size_t size) {
  static const server::TokenTable* const kTable = [] {
    api::Sha256 digest;
    digest.Update(kToken);
    const std::string file = "planner " + api::ToHex(digest.Finish()) + " plan\n";
    absl::StatusOr<server::TokenTable> table = server::TokenTable::Parse(file, "fuzz tokens");
    SP_CHECK(table.ok() && table->size() == 1);
    return new server::TokenTable(*std::move(table));
  }();
  static const std::string kGood = std::string("Bearer ") + kToken;
  std::vector<absl::string_view> values;
  const size_t request_at = SplitCredentials(data, size, &values);
  const bool known = values.size() == 1 && values[0] == kGood;
  for (const char* method : {"Plan", "SolveMhp"}) {
    const absl::StatusOr<std::string> name = kTable->Authorize(values, method);
    const bool may = known && std::string(method) == "Plan";
    SP_CHECK(name.ok() == may);
    if (name.ok()) {
      SP_CHECK(*name == "planner");
      DecodeRequest(data + request_at, size - request_at);
    } else {
      SP_CHECK(name.status().code() ==
               (known ? absl::StatusCode::kPermissionDenied : absl::StatusCode::kUnauthenticated));
    }
  }
}

}  // namespace

void FuzzPlanRequest(const uint8_t* data, size_t size) {
  DecodeRequest(data, size);
  FuzzCallCredentials(data, size);
}

}  // namespace sp::fuzz
