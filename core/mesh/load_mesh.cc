#include "core/mesh/load_mesh.h"

#include <cmath>

#include "absl/strings/str_cat.h"
#include "core/common/status_macros.h"

namespace sp {
namespace {

absl::StatusOr<LoadedMesh> FinishLoad(const PolygonSoup& soup, const std::string& source_name,
                                      const LoadOptions& options, const StopToken& stop) {
  SP_ASSIGN_OR_RETURN(BuiltMesh built, BuildTriangleMesh(soup, options.weld, source_name, stop));
  LoadedMesh out;
  out.mesh = std::move(built.mesh);
  out.input_points = built.input_points;
  out.polygons = built.polygons;
  SP_ASSIGN_OR_RETURN(out.report, AnalyzeAndOrient(out.mesh, options.orient, stop));
  return out;
}

}  // namespace

absl::StatusOr<LoadedMesh> LoadMeshSoup(const PolygonSoup& soup, const std::string& source_name,
                                        const LoadOptions& options, const StopToken& stop) {
  return FinishLoad(soup, source_name, options, stop);
}

absl::StatusOr<LoadedMesh> LoadMeshBytes(absl::string_view bytes, MeshFormat format, const std::string& source_name,
                                         const LoadOptions& options, const StopToken& stop) {
  SP_ASSIGN_OR_RETURN(PolygonSoup soup, ParsePolygonSoup(bytes, format, source_name, options.limits, stop));
  return FinishLoad(soup, source_name, options, stop);
}

absl::StatusOr<LoadedMesh> LoadMeshFile(const std::string& path, const LoadOptions& options, const StopToken& stop) {
  SP_ASSIGN_OR_RETURN(MeshFormat format, MeshFormatFromPath(path));
  SP_ASSIGN_OR_RETURN(std::string bytes, ReadFileBytes(path));
  return LoadMeshBytes(bytes, format, path, options, stop);
}

absl::StatusOr<LoadedMesh> LoadMeshArrays(const std::vector<double>& coordinates, const std::vector<int64_t>& indices,
                                          const std::string& source_name, const LoadOptions& options,
                                          const StopToken& stop) {
  if (coordinates.size() % 3 != 0) {
    return absl::InvalidArgumentError(
        absl::StrCat(source_name, ": vertex coordinate count ", coordinates.size(), " is not a multiple of 3"));
  }
  if (indices.size() % 3 != 0) {
    return absl::InvalidArgumentError(
        absl::StrCat(source_name, ": triangle index count ", indices.size(), " is not a multiple of 3"));
  }
  const int64_t nv = static_cast<int64_t>(coordinates.size() / 3);
  const int64_t nf = static_cast<int64_t>(indices.size() / 3);
  if (nv > options.limits.max_elements || nf > options.limits.max_elements) {
    return absl::InvalidArgumentError(absl::StrCat(source_name, ": ", nv, " vertices / ", nf,
                                                   " triangles exceed the limit of ", options.limits.max_elements));
  }
  PolygonSoup soup;
  soup.points.resize(nv);
  for (int64_t i = 0; i < nv; ++i) {
    for (int c = 0; c < 3; ++c) {
      const double v = coordinates[3 * i + c];
      if (!std::isfinite(v)) {
        return absl::InvalidArgumentError(
            absl::StrCat(source_name, ": vertex ", i, " has a coordinate that is not finite"));
      }
      soup.points[i][c] = v;
    }
  }
  soup.polygon_indices.reserve(indices.size());
  for (int64_t f = 0; f < nf; ++f) {
    int32_t tri[3];
    for (int c = 0; c < 3; ++c) {
      const int64_t v = indices[3 * f + c];
      if (v < 0 || v >= nv) {
        return absl::InvalidArgumentError(
            absl::StrCat(source_name, ": triangle ", f, " has vertex index ", v, " out of range (", nv, " vertices)"));
      }
      tri[c] = static_cast<int32_t>(v);
    }
    soup.AddPolygon(tri, tri + 3);
  }
  SP_RETURN_IF_ERROR(stop.Check());
  return FinishLoad(soup, source_name, options, stop);
}

}  // namespace sp
