// The relative round-off margin the planner's comparisons share: a computed upper bound is padded
// by it before it may prune (so rounding never cuts off the optimum), and a score counts as an
// improvement only when it beats the best by more than it (so rounding noise never counts).
#ifndef SETUP_PLANNER_CORE_COMMON_MARGINS_H_
#define SETUP_PLANNER_CORE_COMMON_MARGINS_H_

namespace sp {

// Relative: covers the rounding of a few norms and dot products of unit vectors in doubles.
inline constexpr double kRelativeMargin = 1e-12;

// An upper bound made safe against its own rounding (for bounds >= 0).
inline constexpr double PaddedBound(double bound) { return bound * (1.0 + kRelativeMargin); }

// Whether `candidate` beats `best` (both >= 0) by more than the margin.
inline constexpr bool Improves(double candidate, double best) { return candidate > best * (1.0 + kRelativeMargin); }

}  // namespace sp

#endif  // SETUP_PLANNER_CORE_COMMON_MARGINS_H_
