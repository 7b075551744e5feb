#include "api/status_convert.h"

#include <map>
#include <string>

#include "core/common/field_error.h"

namespace sp::api {
namespace {

// Highest canonical code (UNAUTHENTICATED = 16) shared by absl::StatusCode and grpc::StatusCode.
constexpr int kLastCanonicalCode = 16;

}  // namespace

std::string ServiceFieldName(absl::string_view core_name) {
  static const auto* const kNames = new std::map<std::string, std::string, std::less<>>{
      {"step.deflection", "load.step_deflection"}, {"step.angular_deflection_deg", "load.step_angular_deflection_deg"},
      {"step.solid", "load.step_solid"},           {"step.all_solids", "load.step_all_solids"},
      {"step_worker.seconds", "--step-timeout"},
  };
  const auto it = kNames->find(core_name);
  return it == kNames->end() ? std::string(core_name) : it->second;
}

grpc::Status ToGrpcStatus(const absl::Status& status) {
  if (status.ok()) return grpc::Status::OK;
  const std::string message(SpellFields(status, ServiceFieldName).message());
  const int code = static_cast<int>(status.code());
  if (code < 0 || code > kLastCanonicalCode) return grpc::Status(grpc::StatusCode::UNKNOWN, message);
  return grpc::Status(static_cast<grpc::StatusCode>(code), message);
}

absl::Status FromGrpcStatus(const grpc::Status& status) {
  if (status.ok()) return absl::OkStatus();
  const int code = static_cast<int>(status.error_code());
  if (code < 0 || code > kLastCanonicalCode) {
    return absl::UnknownError(status.error_message());
  }
  return absl::Status(static_cast<absl::StatusCode>(code), status.error_message());
}

}  // namespace sp::api
