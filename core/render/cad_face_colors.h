// Colours that tell B-rep faces apart (the "colour by CAD face" view of the PLY and PNG): face k
// gets a hue k x the golden angle around the colour wheel, so neighbouring face numbers differ.
#ifndef SETUP_PLANNER_CORE_RENDER_CAD_FACE_COLORS_H_
#define SETUP_PLANNER_CORE_RENDER_CAD_FACE_COLORS_H_

#include <cstdint>
#include <vector>

#include "core/render/plan_render.h"

namespace sp {

// Colour of the 0-based B-rep face `face`.
Rgb CadFaceColor(int32_t face);
// #F colours for a triangle -> B-rep face map (PartSource::triangle_face).
std::vector<Rgb> CadFaceColors(const std::vector<int32_t>& triangle_face);

}  // namespace sp

#endif  // SETUP_PLANNER_CORE_RENDER_CAD_FACE_COLORS_H_
