#include "core/mhp/separable_assignments.h"

#include <algorithm>

#include "core/common/status_macros.h"

namespace sp::mhp_internal {

void SeparableAssignments::Enumerate(const CircleOrder& order, const std::vector<Vec3>& weighted,
                                     const std::vector<size_t>& set, std::vector<Separable>* out, Vec3* total) {
  out->clear();
  *total = Vec3{};
  for (size_t p : set) *total += weighted[p];
  const size_t n = set.size();
  if (n <= 3) {
    for (uint32_t mask = 0; mask < (1u << n); ++mask) {
      Vec3 s1;
      for (size_t q = 0; q < n; ++q) {
        if ((mask >> q) & 1) s1 += weighted[set[q]];
      }
      out->push_back({s1, SIZE_MAX, 0, mask, SIZE_MAX});
    }
    return;
  }
  in_set_.assign(order.size(), 0);
  for (size_t p : set) in_set_[p] = 1;
  sorted_.clear();
  for (size_t p : order.order()) {
    if (in_set_[p]) sorted_.push_back(p);
  }
  SP_CHECK(sorted_.size() == n);  // distinct positions, and the order covers them (k >= n >= 4)
  prefix_.assign(2 * n + 1, Vec3{});
  for (size_t q = 0; q < 2 * n; ++q) prefix_[q + 1] = prefix_[q] + weighted[sorted_[q % n]];
  size_t end = 1;
  for (size_t a = 0; a < n; ++a) {
    const size_t i = sorted_[a];
    const int8_t* row = order.Row(i);
    end = std::max(end, a + 1);
    while (end < a + n && row[sorted_[end % n]] > 0) ++end;
    const Vec3 left = prefix_[end] - prefix_[a + 1];
    size_t antipode = SIZE_MAX;
    if (end < a + n && row[sorted_[end % n]] == 0) antipode = sorted_[end % n];
    const Vec3 on_line = antipode == SIZE_MAX ? weighted[i] : weighted[i] + weighted[antipode];
    const Vec3 right = *total - left - on_line;
    const uint32_t tie_masks = antipode == SIZE_MAX ? 2 : 4;
    for (int open_side = -1; open_side <= 1; open_side += 2) {
      for (uint32_t t = 0; t < tie_masks; ++t) {
        Vec3 s1 = open_side > 0 ? left : right;
        if (t & 1) s1 += weighted[i];
        if (t & 2) s1 += weighted[antipode];
        out->push_back({s1, i, open_side, t, antipode});
      }
    }
  }
}

void SeparableAssignments::FlagsOf(const CircleOrder& order, const std::vector<size_t>& set, const Separable& c,
                                   std::vector<uint8_t>* flags) {
  const size_t n = set.size();
  flags->assign(n, 0);
  if (c.line == SIZE_MAX) {
    for (size_t q = 0; q < n; ++q) (*flags)[q] = (c.ties >> q) & 1;
    return;
  }
  const int8_t* row = order.Row(c.line);
  for (size_t q = 0; q < n; ++q) {
    const size_t p = set[q];
    if (p == c.line) {
      (*flags)[q] = c.ties & 1;
    } else if (p == c.antipode) {
      (*flags)[q] = (c.ties >> 1) & 1;
    } else {
      (*flags)[q] = row[p] == c.open_side ? 1 : 0;
    }
  }
}

}  // namespace sp::mhp_internal
