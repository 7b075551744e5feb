// SplicedArrays (client/plan_json.h) against nlohmann's own dump(1) of the same document with the
// arrays in place: nested at several depths, empty, extreme values; and its refusal when a string
// of the document spells a placeholder.
#include "client/plan_json.h"

#include <climits>
#include <random>
#include <vector>

#include "gtest/gtest.h"

namespace sp::cli {
namespace {

// The same document twice: arrays as placeholders (with `arrays`) or as values.
nlohmann::json Document(const std::vector<std::vector<int32_t>>& lists, SplicedArrays* arrays) {
  auto list = [&](size_t k) -> nlohmann::json {
    if (arrays != nullptr) return arrays->Hold(lists[k]);
    return lists[k];
  };
  nlohmann::json inner = nlohmann::json::array();
  for (size_t k = 2; k < lists.size(); ++k) inner.push_back({{"faces", list(k)}, {"area", 0.5 * k}});
  return {{"a_first", list(0)},
          {"file", "part \x02.stl"},
          {"nested", {{"deeper", {{"list", list(1)}, {"n", 3}}}, {"items", inner}}},
          {"plain", {1, 2, 3}}};
}

TEST(SplicedArrays, WritesWhatNlohmannWrites) {
  std::mt19937_64 rng(3);
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<std::vector<int32_t>> lists(2 + trial % 5);
    for (auto& l : lists) {
      l.resize(rng() % 4 == 0 ? 0 : rng() % 50);
      for (int32_t& v : l) v = static_cast<int32_t>(rng());
    }
    lists[0].push_back(INT_MIN);
    lists[0].push_back(INT_MAX);
    lists[0].push_back(0);
    lists[0].push_back(-1);
    SplicedArrays arrays;
    const nlohmann::json held = Document(lists, &arrays);
    std::string text;
    ASSERT_TRUE(arrays.Dump(held, &text)) << trial;
    EXPECT_EQ(text, Document(lists, nullptr).dump(1)) << trial;
  }
}

TEST(SplicedArrays, RefusesWhenADocumentStringSpellsAPlaceholder) {
  const std::vector<int32_t> values = {1, 2};
  SplicedArrays arrays;
  nlohmann::json j = {{"faces", arrays.Hold(values)}};
  std::string text;
  ASSERT_TRUE(arrays.Dump(j, &text));
  j["file"] = j["faces"];  // a second occurrence
  EXPECT_FALSE(arrays.Dump(j, &text));
  SplicedArrays missing;
  missing.Hold(values);  // never put in the document
  EXPECT_FALSE(missing.Dump(nlohmann::json{{"x", 1}}, &text));
}

}  // namespace
}  // namespace sp::cli
