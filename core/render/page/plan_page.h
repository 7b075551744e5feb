// The plan as one self-contained HTML page a person opens from disk: the part coloured by setup
// (the PNG's palette, core/render/plan_render.h), unassigned and unreachable faces apart, each
// setup's tool axis as an arrow, a spindle view per setup (the part turned by the setup's rotation
// so the tool axis is +Z), a toggle per setup, the face under the pointer (index, setup, angle to
// the tool axis, CAD face), orbit/pan/zoom, and the summary. docs/USAGE.md says what each control
// does. Last stage of the pipeline (SetupPlan -> file), like the PNG; the CLI writes it and the
// server returns it (PlanResponse.html_page).
//
// Nothing is fetched when the page opens: three.js (pinned by web/package-lock.json) and the page's
// script are embedded into this library at build time (core/render/page/CMakeLists.txt), the mesh
// travels as base64 little-endian buffers (float32 positions relative to the bounding-box centre,
// uint32 indices, int8 setup per face), about 24 bytes per face plus 2.1 MB of three.js.
#ifndef SETUP_PLANNER_CORE_RENDER_PAGE_PLAN_PAGE_H_
#define SETUP_PLANNER_CORE_RENDER_PAGE_PLAN_PAGE_H_

#include <cstdint>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "core/mesh/triangle_mesh.h"
#include "core/plan/setup_plan.h"

namespace sp {

struct PlanPageOptions {
  std::string title;       // shown as the page's heading, e.g. the mesh's file name (HTML-escaped)
  double tool_radius = 0;  // mesh units, shown in the summary
  double stepover = 0;     // > 0: scallop heights are shown (plan.face_scallop_height)
  // #F or empty: the CAD (B-rep) face of each triangle, 1-based as FreeCAD's "FaceN", 0 = none.
  // Shown on hover when present.
  std::vector<int32_t> triangle_cad_face;
};

// Whether this build embedded three.js (false: PlanPageHtml is FailedPrecondition).
bool PlanPageAvailable();

// The page's bytes (UTF-8 HTML). InvalidArgument when plan.face_setup or
// options.triangle_cad_face do not have #F entries, a face's setup is neither a setup index nor
// kUnassignedFace / kInvalidFace, an unreachable face index is out of range, or the plan has more
// than 127 setups; FailedPrecondition when three.js was not embedded at build time.
absl::StatusOr<std::string> PlanPageHtml(const TriangleMesh& mesh, const SetupPlan& plan,
                                         const PlanPageOptions& options = {});

}  // namespace sp

#endif  // SETUP_PLANNER_CORE_RENDER_PAGE_PLAN_PAGE_H_
