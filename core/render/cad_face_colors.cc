#include "core/render/cad_face_colors.h"

#include <cmath>

namespace sp {

Rgb CadFaceColor(int32_t face) {
  // Hue steps of the golden angle (137.5 degrees); saturation and value alternate over three
  // bands so faces 3 apart are not just a small hue shift.
  const double hue = std::fmod(face * 137.50776405003785, 360.0) / 60.0;
  const double s = face % 3 == 0 ? 0.65 : (face % 3 == 1 ? 0.45 : 0.8);
  const double v = face % 2 == 0 ? 0.92 : 0.78;
  const double c = v * s;
  const double x = c * (1 - std::abs(std::fmod(hue, 2.0) - 1));
  double r = 0, g = 0, b = 0;
  switch (static_cast<int>(hue) % 6) {
    case 0:
      r = c, g = x;
      break;
    case 1:
      r = x, g = c;
      break;
    case 2:
      g = c, b = x;
      break;
    case 3:
      g = x, b = c;
      break;
    case 4:
      r = x, b = c;
      break;
    default:
      r = c, b = x;
      break;
  }
  const double m = v - c;
  auto byte = [m](double u) { return static_cast<uint8_t>(std::lround(255.0 * (u + m))); };
  return {byte(r), byte(g), byte(b)};
}

std::vector<Rgb> CadFaceColors(const std::vector<int32_t>& triangle_face) {
  std::vector<Rgb> out(triangle_face.size());
  for (size_t t = 0; t < out.size(); ++t) out[t] = CadFaceColor(triangle_face[t]);
  return out;
}

}  // namespace sp
