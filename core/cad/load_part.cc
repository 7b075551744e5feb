#include "core/cad/load_part.h"

#include <utility>

#include "absl/strings/str_cat.h"
#include "core/cad/threemf_io.h"
#include "core/common/status_macros.h"

namespace sp {

absl::StatusOr<LoadedPart> FinishPart(CadTessellation tessellation, const std::string& source_name,
                                      const LoadOptions& options, const StopToken& stop) {
  const PartSource& source = tessellation.source;
  if (!source.triangle_face.empty()) {
    if (static_cast<int64_t>(source.triangle_face.size()) != tessellation.soup.polygon_count()) {
      return absl::InvalidArgumentError(absl::StrCat(source_name, ": ", source.triangle_face.size(),
                                                     " B-rep face labels for ", tessellation.soup.polygon_count(),
                                                     " triangles"));
    }
    for (int32_t f : source.triangle_face) {
      if (f < 0 || f >= source.face_count) {
        return absl::InvalidArgumentError(
            absl::StrCat(source_name, ": B-rep face label ", f, " outside 0..", source.face_count - 1));
      }
    }
  }
  for (int64_t k = 0; k < tessellation.soup.polygon_count(); ++k) {
    if (tessellation.soup.polygon_offsets[k + 1] - tessellation.soup.polygon_offsets[k] != 3) {
      return absl::InvalidArgumentError(
          absl::StrCat(source_name, ": polygon ", k, " of the tessellation is not a triangle"));
    }
  }
  SP_ASSIGN_OR_RETURN(LoadedMesh loaded, LoadMeshSoup(tessellation.soup, source_name, options, stop));
  LoadedPart out;
  out.loaded = std::move(loaded);
  out.source = std::move(tessellation.source);
  return out;
}

absl::StatusOr<LoadedPart> LoadPartBytes(absl::string_view bytes, MeshFormat format, const std::string& source_name,
                                         const PartLoadOptions& options, const StopToken& stop) {
  if (format == MeshFormat::kStep) {
    SP_ASSIGN_OR_RETURN(CadTessellation t,
                        options.step_in_process != nullptr
                            ? options.step_in_process(bytes, source_name, options.step, stop)
                            : ReadStepInChild(bytes, source_name, options.step, options.step_worker, stop));
    if (t.soup.polygon_count() > options.mesh.limits.max_elements) {
      return absl::InvalidArgumentError(absl::StrCat(source_name, ": the tessellation has ", t.soup.polygon_count(),
                                                     " triangles, more than the limit of ",
                                                     options.mesh.limits.max_elements, " (raise --deflection)"));
    }
    return FinishPart(std::move(t), source_name, options.mesh, stop);
  }
  if (format == MeshFormat::k3mf) {
    SP_ASSIGN_OR_RETURN(CadTessellation t, Read3mf(bytes, source_name, options.mesh.limits));
    SP_RETURN_IF_ERROR(stop.Check());
    return FinishPart(std::move(t), source_name, options.mesh, stop);
  }
  SP_ASSIGN_OR_RETURN(LoadedMesh loaded, LoadMeshBytes(bytes, format, source_name, options.mesh, stop));
  LoadedPart out;
  out.loaded = std::move(loaded);
  out.source.format = MeshFormatName(format);
  return out;
}

absl::StatusOr<LoadedPart> LoadPartFile(const std::string& path, const PartLoadOptions& options,
                                        const StopToken& stop) {
  SP_ASSIGN_OR_RETURN(MeshFormat format, MeshFormatFromPath(path));
  SP_ASSIGN_OR_RETURN(std::string bytes, ReadFileBytes(path));
  return LoadPartBytes(bytes, format, path, options, stop);
}

}  // namespace sp
