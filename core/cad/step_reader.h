// STEP (AP203 / AP214) B-rep input: reads the file with OpenCASCADE 7.6, picks the solid(s) to plan
// and tessellates them with BRepMesh_IncrementalMesh so that every triangle knows its B-rep face.
// The only translation unit of the project that includes OpenCASCADE (step_reader.cc).
//
// Face numbering: faces are 1..n in TopExp::MapShapes(planned shape, TopAbs_FACE) order, which is
// FreeCAD's "FaceN" numbering of the same shape. Reversed faces keep outward triangles (the winding
// follows the face's orientation in the shell). Edges shared by two faces, seams and vertices are
// discretised once by BRepMesh; their nodes become one point of the soup, so a closed solid gives a
// closed mesh without any tolerance.
#ifndef SETUP_PLANNER_CORE_CAD_STEP_READER_H_
#define SETUP_PLANNER_CORE_CAD_STEP_READER_H_

#include <string>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "core/cad/cad_part.h"
#include "core/common/stop_token.h"

namespace sp {

// Defaults and limits (docs/USAGE.md, "CAD input").
inline constexpr double kDefaultRelativeDeflection = 1e-3;                  // x the planned shape's box diagonal
inline constexpr double kMinRelativeDeflection = 1e-5;                      // smaller is InvalidArgument
inline constexpr double kDefaultAngularDeflectionDeg = 11.459155902616464;  // 0.2 rad
inline constexpr double kMinAngularDeflectionDeg = 0.5;
inline constexpr double kMaxAngularDeflectionDeg = 90.0;

struct StepOptions {
  // Linear deflection (file units): the largest distance between a triangle and its B-rep face.
  // 0 = kDefaultRelativeDeflection x the bounding-box diagonal of what is planned.
  double deflection = 0.0;
  // Angular deflection in degrees: the largest angle between the normals of neighbouring
  // triangles on a curved face.
  double angular_deflection_deg = kDefaultAngularDeflectionDeg;
  // 1-based solid to plan; 0 = the file's only solid.
  int solid = 0;
  // Plan every solid of the file together as one workpiece.
  bool all_solids = false;
};

// InvalidArgument naming the option ("--deflection", "--angular-deflection", "--solid") when out of
// range; the relative deflection bound is checked in ReadStep once the size is known.
absl::Status ValidateStepOptions(const StepOptions& options);

// Reads and tessellates STEP `bytes`. Errors name `source_name`:
//  * InvalidArgument: not a STEP file OCCT can read, no B-rep face, several solids and neither
//    `solid` nor `all_solids` (the message lists every solid: index, name, faces, bounding box),
//    `solid` out of range, a deflection below the limit, or any OpenCASCADE exception (its type
//    and message are quoted);
//  * Cancelled / DeadlineExceeded from `stop` (polled by OCCT's progress indicator).
// OpenCASCADE's STEP translator keeps global state, so calls are serialised by a mutex.
absl::StatusOr<CadTessellation> ReadStep(absl::string_view bytes, const std::string& source_name,
                                         const StepOptions& options, const StopToken& stop = {});

}  // namespace sp

#endif  // SETUP_PLANNER_CORE_CAD_STEP_READER_H_
