// Base64 (RFC 4648, standard alphabet, '=' padding) of the binary buffers that carry the mesh in
// the HTML plan page; the page decodes them with the browser's atob().
#ifndef SETUP_PLANNER_CORE_RENDER_PAGE_BASE64_H_
#define SETUP_PLANNER_CORE_RENDER_PAGE_BASE64_H_

#include <cstddef>
#include <cstdint>
#include <string>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"

namespace sp {

// 4 * ceil(size / 3) characters.
std::string Base64Encode(const void* data, size_t size);
// InvalidArgument for a length that is not a multiple of 4, a character outside the alphabet or
// misplaced padding. Used by the tests to read pages back.
absl::StatusOr<std::string> Base64Decode(absl::string_view text);

}  // namespace sp

#endif  // SETUP_PLANNER_CORE_RENDER_PAGE_BASE64_H_
