// Pictures of a plan so a person can judge it at a glance: the part coloured by setup, as a PLY
// with per-face colours (MeshLab opens it) and as a PNG rendered by ray casting (Embree, through
// core/visibility's RayCaster) with the setup directions drawn as arrows and a legend.
// Last stage of the pipeline (SetupPlan -> files); used by the CLI.
#ifndef SETUP_PLANNER_CORE_RENDER_PLAN_RENDER_H_
#define SETUP_PLANNER_CORE_RENDER_PLAN_RENDER_H_

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "core/mesh/triangle_mesh.h"
#include "core/plan/setup_plan.h"

namespace sp {

using Rgb = std::array<uint8_t, 3>;

// Colour of setup k (a fixed palette, repeating after 8), of unassigned and of invalid faces.
Rgb SetupColor(int32_t setup);
// Colour of the unassigned faces that no direction at all reaches with the tool
// (plan.unreachable_faces); the HTML page marks them apart from the other unassigned faces.
Rgb UnreachableColor();
// #F colours for plan.face_setup.
std::vector<Rgb> FaceColors(const SetupPlan& plan);

// Binary PLY of `mesh` with each face coloured by its setup. InvalidArgument naming the path
// when it cannot be written; FailedPrecondition-free: sizes are checked (InvalidArgument when
// plan.face_setup does not have #F entries).
// `face_colors` (#F, e.g. CadFaceColors) replaces the setup colours when not empty.
absl::Status WritePlanPly(const std::string& path, const TriangleMesh& mesh, const SetupPlan& plan,
                          const std::vector<Rgb>& face_colors = {});

struct RenderOptions {
  int panel_width = 640;  // pixels per view
  int panel_height = 520;
  // #F colours instead of the setup colours (e.g. CadFaceColors); empty = by setup. The legend
  // then says what the colours mean instead of listing setups.
  std::vector<Rgb> face_colors;
};

// An RGB raster, row-major from the top-left, 3 bytes per pixel.
struct Image {
  int width = 0;
  int height = 0;
  std::vector<uint8_t> rgb;
};

// Two views side by side, each looking at the part along (roughly) one setup direction, tilted
// so that direction's arrow is visible; faces are Lambert-shaded in their setup colour, arrows
// from the part's centre show every setup direction, and a legend names the colours.
absl::StatusOr<Image> RenderPlan(const TriangleMesh& mesh, const SetupPlan& plan, const RenderOptions& options = {});
absl::Status WritePng(const std::string& path, const Image& image);

}  // namespace sp

#endif  // SETUP_PLANNER_CORE_RENDER_PLAN_RENDER_H_
