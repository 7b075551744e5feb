#include "core/cad/cad_face_results.h"

#include "absl/strings/str_cat.h"

namespace sp {

absl::StatusOr<std::vector<CadFaceResult>> CadFaceResults(const TriangleMesh& mesh,
                                                          const std::vector<int32_t>& face_setup, int32_t setup_count,
                                                          const std::vector<int32_t>& triangle_face,
                                                          int32_t face_count) {
  const size_t nf = mesh.faces.size();
  if (face_setup.size() != nf || triangle_face.size() != nf) {
    return absl::InvalidArgumentError(absl::StrCat("cad faces: ", face_setup.size(), " setups and ",
                                                   triangle_face.size(), " face labels for ", nf, " triangles"));
  }
  if (face_count < 0 || setup_count < 0) {
    return absl::InvalidArgumentError("cad faces: negative face or setup count");
  }
  std::vector<CadFaceResult> out(face_count);
  std::vector<std::vector<int64_t>> triangles_per_setup(face_count, std::vector<int64_t>(setup_count, 0));
  for (int32_t f = 0; f < face_count; ++f) {
    out[f].face = f;
    out[f].area_per_setup.assign(setup_count, 0.0);
  }
  for (size_t t = 0; t < nf; ++t) {
    const int32_t f = triangle_face[t];
    const int32_t s = face_setup[t];
    if (f < 0 || f >= face_count) {
      return absl::InvalidArgumentError(
          absl::StrCat("cad faces: triangle ", t, " has face label ", f, " outside 0..", face_count - 1));
    }
    if (s < -2 || s >= setup_count) {
      return absl::InvalidArgumentError(
          absl::StrCat("cad faces: triangle ", t, " has setup ", s, " outside -2..", setup_count - 1));
    }
    CadFaceResult& r = out[f];
    const double a = FaceArea(mesh, static_cast<int32_t>(t));
    r.area += a;
    ++r.triangles;
    if (s >= 0) {
      r.area_per_setup[s] += a;
      ++triangles_per_setup[f][s];
    } else if (s == -1) {
      r.unassigned_area += a;
    }
  }
  for (int32_t f = 0; f < face_count; ++f) {
    CadFaceResult& r = out[f];
    int used = 0;
    for (int32_t s = 0; s < setup_count; ++s) {
      if (triangles_per_setup[f][s] == 0) continue;
      ++used;
      if (r.setup < 0 || r.area_per_setup[s] > r.area_per_setup[r.setup]) r.setup = s;
    }
    r.split = used > 1;
  }
  return out;
}

}  // namespace sp
