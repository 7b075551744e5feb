// Angle vocabulary every module shares: pi and the degree/radian factors (one definition, so no
// file carries its own digits of pi).
#ifndef SETUP_PLANNER_CORE_COMMON_ANGLES_H_
#define SETUP_PLANNER_CORE_COMMON_ANGLES_H_

namespace sp {

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kDegToRad = kPi / 180.0;
inline constexpr double kRadToDeg = 180.0 / kPi;

}  // namespace sp

#endif  // SETUP_PLANNER_CORE_COMMON_ANGLES_H_
