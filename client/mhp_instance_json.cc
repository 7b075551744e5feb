// The MHP instance JSON of `setup-planner mhp` (docs/MHP.md), parsed into a validated
// core/mhp MhpInstance. Its own file so that the fuzzer (fuzz/) and the CLI share one parser.
#include "client/mhp_instance_json.h"

#include <cmath>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "core/common/status_macros.h"
#include "nlohmann/json.hpp"

namespace sp::cli {

using nlohmann::json;

namespace {

absl::StatusOr<Vec3> ReadVec3(const json& j, const std::string& field) {
  if (!j.is_array() || j.size() != 3) {
    return absl::InvalidArgumentError(field + ": expected an array of 3 numbers");
  }
  Vec3 v;
  for (int k = 0; k < 3; ++k) {
    if (!j[k].is_number()) return absl::InvalidArgumentError(absl::StrCat(field, "[", k, "]: not a number"));
    v[k] = j[k].get<double>();
    if (!std::isfinite(v[k])) return absl::InvalidArgumentError(absl::StrCat(field, "[", k, "]: not finite"));
  }
  return v;
}

// The optional array doc[key], one entry per normal: nullptr when absent or null.
absl::StatusOr<const json*> OptionalArrayOfLength(const json& doc, const std::string& key, size_t m) {
  if (!doc.contains(key) || doc[key].is_null()) return nullptr;
  const json& a = doc[key];
  if (!a.is_array()) return absl::InvalidArgumentError(key + ": not an array");
  if (a.size() != m) {
    return absl::InvalidArgumentError(absl::StrCat(key, ": length ", a.size(), " differs from normals length ", m));
  }
  return &a;
}

}  // namespace

absl::StatusOr<MhpInstance> ParseMhpInstanceJson(const std::string& text, const std::string& path) {
  // nlohmann::json throws on malformed input; the exception stops here.
  json doc = json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (doc.is_discarded()) return absl::InvalidArgumentError(path + ": not valid JSON");
  if (!doc.is_object()) return absl::InvalidArgumentError(path + ": expected a JSON object");
  if (!doc.contains("normals") || !doc["normals"].is_array()) {
    return absl::InvalidArgumentError(path + ": normals: missing or not an array");
  }
  MhpInstance instance;
  const json& normals = doc["normals"];
  for (size_t i = 0; i < normals.size(); ++i) {
    auto v = ReadVec3(normals[i], absl::StrCat("normals[", i, "]"));
    if (!v.ok()) return v.status();
    if (v->x == 0 && v->y == 0 && v->z == 0) {
      return absl::InvalidArgumentError(absl::StrCat("normals[", i, "]: zero vector"));
    }
    const Vec3 n = Normalized(*v);
    if (!IsFinite(n) || Norm(n) == 0.0) {
      return absl::InvalidArgumentError(absl::StrCat("normals[", i, "]: cannot be normalised"));
    }
    instance.normals.push_back(n);
  }
  const size_t m = instance.normals.size();
  SP_ASSIGN_OR_RETURN(const json* weights, OptionalArrayOfLength(doc, "weights", m));
  if (weights != nullptr) {
    const json& w = *weights;
    for (size_t i = 0; i < m; ++i) {
      if (!w[i].is_number()) return absl::InvalidArgumentError(absl::StrCat("weights[", i, "]: not a number"));
      instance.weights.push_back(w[i].get<double>());
    }
  }
  SP_ASSIGN_OR_RETURN(const json* duals, OptionalArrayOfLength(doc, "duals", m));
  if (duals != nullptr) {
    const json& d = *duals;
    for (size_t i = 0; i < m; ++i) {
      if (d[i].is_null()) {
        instance.duals.push_back(SphericalPolygon::Hemisphere(instance.normals[i]));
        continue;
      }
      if (!d[i].is_array()) {
        return absl::InvalidArgumentError(absl::StrCat("duals[", i, "]: expected null or an array"));
      }
      std::vector<Vec3> hs;
      for (size_t k = 0; k < d[i].size(); ++k) {
        auto h = ReadVec3(d[i][k], absl::StrCat("duals[", i, "][", k, "]"));
        if (!h.ok()) return h.status();
        hs.push_back(*h);
      }
      instance.duals.push_back(SphericalPolygon::FromHalfspaces(std::move(hs)));
    }
  }
  const absl::Status valid = ValidateMhpInstance(instance);
  if (!valid.ok()) return valid;
  return instance;
}

}  // namespace sp::cli
