// Internal to core/mhp: the two windows of the sweep about one pivot (Tang & Liu 2005, §4.3, made
// incremental; docs/MHP.md, "The sweep"). The normals other than the pivot are grouped into rays
// of equal angle about it; the circle through ray s puts a contiguous window of the doubled ray
// sequence on each side, and both windows only move forward as s advances.
#ifndef SETUP_PLANNER_CORE_MHP_SLIDING_WINDOW_H_
#define SETUP_PLANNER_CORE_MHP_SLIDING_WINDOW_H_

#include <cstddef>
#include <vector>

#include "core/common/vec3.h"
#include "core/spherical/spherical_polygon.h"

namespace sp::mhp_internal {

// Normals with one angle about the pivot.
struct Ray {
  std::vector<int> members;  // unique-direction indices with this angle about the pivot
  Vec3 sum;                  // their weighted normals, summed in member order
  double weight = 0.0;       // their weights, summed
  SphericalPolygon dual;     // the intersection of their duals
  int min_index = 0;
};

// Sliding-window aggregate (two stacks) over indices into a ray sequence read cyclically (index
// i means rays[i % rays.size()]): the front stack stores suffix aggregates, the back stack one
// running aggregate, so each element is combined O(1) times while in the window. Sums are kept
// eagerly (one vector add). Dual intersections are extended lazily, only when a circle needs
// them (most circles are pruned by the bound and never do): each element still enters each
// aggregate at most once per stack lifetime, so the amortised bound is unchanged. Indices are
// pushed in increasing order (below twice the number of rays) and popped from the front.
class WindowAggregate {
 public:
  // `rays` must outlive the window (may be null for a window that stays empty).
  explicit WindowAggregate(const std::vector<Ray>* rays) : rays_(rays) {}

  // Empties the window for the next pivot, keeping the buffers: freeing and regrowing them per
  // pivot made glibc return pages to the kernel and fault them back in.
  void Reset();

  bool empty() const { return front_.empty() && back_.empty(); }
  void Push(int index);
  // The oldest index in the window (not empty).
  int Front();
  void Pop();
  // Sum of the window's rays' sums, and the intersection of their duals (the whole sphere for an
  // empty window). The sum is added in stack order, not in index order.
  Vec3 Sum() const { return (front_.empty() ? Vec3{} : front_sum_.back()) + back_sum_; }
  SphericalPolygon Dual();

 private:
  // Indices are below 2 * rays_->size() (the doubled sequence): no division needed.
  const Ray& ray(int index) const {
    const int n = static_cast<int>(rays_->size());
    return (*rays_)[index < n ? index : index - n];
  }
  void Transfer();

  const std::vector<Ray>* rays_;
  // The front stack, bottom first: its indices, the sums of each entry and every entry below it,
  // and likewise the duals, valid for the lowest front_ready_ entries (kept apart from the sums so
  // that a transfer touches no polygon; the polygons' buffers are reused).
  std::vector<int> front_;
  std::vector<Vec3> front_sum_;
  std::vector<SphericalPolygon> front_dual_;
  size_t front_ready_ = 0;
  std::vector<int> back_;
  size_t back_ready_ = 0;
  Vec3 back_sum_;
  SphericalPolygon back_dual_;
};

}  // namespace sp::mhp_internal

#endif  // SETUP_PLANNER_CORE_MHP_SLIDING_WINDOW_H_
