// What a CAD reader (STEP, 3MF) hands to the Mesh stage besides the triangles: the B-rep faces the
// triangles came from, the solids of the file and its length unit. Plain value types: no OCCT or
// lib3mf type appears here or in any other public header of core/cad.
#ifndef SETUP_PLANNER_CORE_CAD_CAD_PART_H_
#define SETUP_PLANNER_CORE_CAD_CAD_PART_H_

#include <cstdint>
#include <string>
#include <vector>

#include "core/common/bounding_box.h"
#include "core/mesh/polygon_soup.h"

namespace sp {

// One solid of a STEP file, numbered 1..n in TopExp::MapShapes(shape, TopAbs_SOLID) order.
struct CadSolid {
  int32_t index = 0;   // 1-based, the value --solid takes
  std::string name;    // the STEP entity's name; "" when the file gives none
  int32_t faces = 0;   // B-rep faces of this solid
  BoundingBox bounds;  // file units
};

// What was planned out of the file.
enum class CadTopology {
  kMesh,       // a mesh file (STL, OBJ, PLY, OFF, 3MF): no B-rep faces
  kSolid,      // one solid (the only one, or the one --solid picked)
  kSolids,     // every solid together as one workpiece (--all-solids)
  kFacesOnly,  // no solid: the faces of a shell or surface model
};

const char* CadTopologyName(CadTopology topology);  // "mesh", "solid", "solids", "faces"

// Length unit of the file. The mesh is always in file units; this only reports them.
struct LengthUnit {
  std::string name;          // "mm", "inch", "m", ...; "" when the format has no unit (STL)
  double millimetres = 0.0;  // one file unit in mm; 0 when unknown
};

// Where a part's triangles came from: everything a reader knows beyond the triangles themselves.
struct PartSource {
  std::string format;  // "step", "3mf", "stl", ...
  // #F: the 0-based B-rep face each triangle came from (name "Face<i + 1>", CadFaceName); empty
  // when the input has no B-rep faces (mesh formats).
  std::vector<int32_t> triangle_face;
  int32_t face_count = 0;                        // B-rep faces of what was planned (Face1..FaceN)
  std::vector<int32_t> faces_without_triangles;  // 0-based faces the mesher gave no triangle
  std::vector<CadSolid> solids;                  // every solid in the file (STEP), planned or not
  CadTopology topology = CadTopology::kMesh;
  std::vector<int32_t> planned_solids;  // 1-based indices of the solids in the mesh
  LengthUnit unit;
  double deflection = 0.0;              // linear deflection used (file units); 0 for meshes
  double angular_deflection_rad = 0.0;  // angular deflection used; 0 for meshes
  int32_t mesh_objects = 0;             // 3MF: mesh objects placed by the build items
  std::string note;                     // what the reader decided, for the user ("" = nothing)

  bool has_cad_faces() const { return face_count > 0 && !triangle_face.empty(); }
};

// A tessellated CAD file before welding and validation (core/cad/load_part.h finishes it).
struct CadTessellation {
  // Triangles only, polygon i = triangle i = source.triangle_face[i]. Points shared by adjacent
  // B-rep faces (shared edges, seams, vertices) are one point, so the exact weld closes the mesh
  // where the solid is closed.
  PolygonSoup soup;
  PartSource source;
};

// "Face12" for the 0-based index 11: FreeCAD's name of the B-rep face.
std::string CadFaceName(int32_t face);

}  // namespace sp

#endif  // SETUP_PLANNER_CORE_CAD_CAD_PART_H_
