#include "core/cad/cad_part.h"

#include "absl/strings/str_cat.h"

namespace sp {

const char* CadTopologyName(CadTopology topology) {
  switch (topology) {
    case CadTopology::kMesh:
      return "mesh";
    case CadTopology::kSolid:
      return "solid";
    case CadTopology::kSolids:
      return "solids";
    case CadTopology::kFacesOnly:
      return "faces";
  }
  return "?";
}

std::string CadFaceName(int32_t face) { return absl::StrCat("Face", face + 1); }

}  // namespace sp
