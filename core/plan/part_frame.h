// The part's own frame: three orthonormal axes taken from the part's largest planar regions, so
// that the axes the planner prefers and reports turn with the part when the file places it
// turned (docs/MHP.md, "The part's frame"). Used by the candidate directions (frame directions
// and their great circles) and by what each setup reports (nearest part axis and angle).
#ifndef SETUP_PLANNER_CORE_PLAN_PART_FRAME_H_
#define SETUP_PLANNER_CORE_PLAN_PART_FRAME_H_

#include <string>
#include <vector>

#include "core/common/vec3.h"

namespace sp {

struct FaceFrame;

struct PartFrame {
  // Unit, orthogonal, right-handed (z = x cross y), in the file's coordinates.
  Vec3 x{1, 0, 0};
  Vec3 y{0, 1, 0};
  Vec3 z{0, 0, 1};
  // False: the part has no planar region of at least kFramePlanarShare of its area, and the frame
  // is the file's X, Y, Z.
  bool from_planar_faces = false;
};

// Faces whose normals lie within kFrameGroupAngle rad of a group's first (largest) face form one
// planar region; regions of at least kFramePlanarShare of the area count.
inline constexpr double kFrameGroupAngle = 1e-3;
inline constexpr double kFramePlanarShare = 0.01;
// The second axis comes from the largest region whose normal is at least this far (rad) from
// the first axis and from its opposite.
inline constexpr double kFrameSecondAxisAngle = 0.2;

// z: the area-weighted mean normal of the largest planar region (faces by area, largest first,
// ties by index, each joining the region of the first earlier seed within kFrameGroupAngle);
// x: the largest region's normal far enough from the line of z, made orthogonal to z (when
// there is none, the file axis least aligned with z, made orthogonal); y = z cross x. Regions
// whose areas agree to 1e-5 relative (a box's opposite faces) are ordered by the spread of
// their faces' offsets along the normal (the side with a pocket floor or a step first), then by
// face count. Every rule
// uses areas, angles and face order only, so a turned part gets the turned frame (up to the
// choices among regions of equal area, which a symmetric part such as a cube has several of).
// Cost: O(#F log #F) for the sort, one hash lookup per face.
PartFrame ComputePartFrame(const FaceFrame& faces);

// The nearest of +-x, +-y, +-z of `frame` to the unit direction d: its name ("+X" ... "-Z", the
// part's axes) in *name and the angle between them (rad). Ties keep the first in that order.
double NearestFrameAxis(const PartFrame& frame, const Vec3& d, std::string* name);

// The six directions +x, -x, +y, -y, +z, -z.
std::vector<Vec3> FrameAxisDirections(const PartFrame& frame);

}  // namespace sp

#endif  // SETUP_PLANNER_CORE_PLAN_PART_FRAME_H_
