#include "api/mhp_convert.h"

#include "absl/strings/str_cat.h"

namespace sp::api {
namespace {

namespace v1 = ::setupplanner::v1;

Vec3 FromProto(const v1::Vec3& v) { return {v.x(), v.y(), v.z()}; }

}  // namespace

absl::StatusOr<MhpInstance> MhpInstanceFromProto(const v1::MhpRequest& request) {
  MhpInstance instance;
  instance.normals.reserve(request.normals_size());
  for (const v1::Vec3& n : request.normals()) instance.normals.push_back(FromProto(n));
  instance.weights.assign(request.weights().begin(), request.weights().end());
  instance.duals.reserve(request.duals_size());
  for (int i = 0; i < request.duals_size(); ++i) {
    std::vector<Vec3> halfspaces;
    for (int k = 0; k < request.duals(i).halfspaces_size(); ++k) {
      const Vec3 h = FromProto(request.duals(i).halfspaces(k));
      // FromHalfspaces treats non-finite input as a programming error (SP_CHECK).
      if (!IsFinite(h)) {
        return absl::InvalidArgumentError(absl::StrCat("duals[", i, "].halfspaces[", k, "]: not finite"));
      }
      halfspaces.push_back(h);
    }
    instance.duals.push_back(SphericalPolygon::FromHalfspaces(std::move(halfspaces)));
  }
  return instance;
}

MhpOptions MhpOptionsFromProto(const v1::MhpRequest& request) {
  MhpOptions options;
  if (request.max_branch_nodes() > 0) options.max_branch_nodes = request.max_branch_nodes();
  return options;
}

void MhpSolutionToProto(const MhpSolution& solution, v1::MhpResponse* out) {
  out->set_feasible(solution.feasible);
  out->set_reason(solution.reason);
  out->set_objective(solution.objective);
  out->set_proven_optimal(solution.proven_optimal);
  for (const MhpSide& side : solution.sides) {
    v1::MhpSide* s = out->add_sides();
    s->mutable_direction()->set_x(side.direction.x);
    s->mutable_direction()->set_y(side.direction.y);
    s->mutable_direction()->set_z(side.direction.z);
    s->mutable_members()->Add(side.members.begin(), side.members.end());
  }
  v1::MhpStats* stats = out->mutable_stats();
  stats->set_input_normals(solution.stats.input_normals);
  stats->set_unique_normals(solution.stats.unique_normals);
  stats->set_circles(solution.stats.circles);
  stats->set_degenerate_circles(solution.stats.degenerate_circles);
  stats->set_truncated_circles(solution.stats.truncated_circles);
  stats->set_assignments(solution.stats.assignments);
  stats->set_evaluated(solution.stats.evaluated);
  stats->set_pruned(solution.stats.pruned);
}

}  // namespace sp::api
