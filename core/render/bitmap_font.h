// A 5 x 7 pixel font for the PNG legend (upper-case letters, digits and a few signs), drawn
// by hand for this project so the renderer needs no font library.
#ifndef SETUP_PLANNER_CORE_RENDER_BITMAP_FONT_H_
#define SETUP_PLANNER_CORE_RENDER_BITMAP_FONT_H_

#include <array>
#include <cstdint>

namespace sp::render_internal {

// Rows top to bottom; bit 4 is the leftmost pixel. Unknown characters are blank.
std::array<uint8_t, 7> Glyph(char c);

}  // namespace sp::render_internal

#endif  // SETUP_PLANNER_CORE_RENDER_BITMAP_FONT_H_
