#include "core/common/field_error.h"

#include <string>

#include "gtest/gtest.h"

namespace sp {
namespace {

std::string Upper(absl::string_view name) {
  std::string out(name);
  for (char& c : out) c = c == '.' ? '-' : static_cast<char>(c - 'a' + 'A');
  return out;
}

TEST(FieldError, RecordsTheNameWhereItStands) {
  const absl::Status s = FieldError("step.solid", "5 is too many");
  EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(s.message(), "step.solid: 5 is too many");
  const std::vector<NamedField> fields = NamedFields(s);
  ASSERT_EQ(fields.size(), 1u);
  EXPECT_EQ(fields[0].offset, 0u);
  EXPECT_EQ(fields[0].name, "step.solid");
}

TEST(FieldError, APrefixShiftsTheNamesAndKeepsTheCode) {
  const absl::Status s = PrefixMessage(
      FieldMessage().Text("a ").Field("x.y").Text(" b ").Field("z.w").Status(absl::StatusCode::kOutOfRange), "f.stp: ");
  EXPECT_EQ(s.code(), absl::StatusCode::kOutOfRange);
  EXPECT_EQ(s.message(), "f.stp: a x.y b z.w");
  const std::vector<NamedField> fields = NamedFields(s);
  ASSERT_EQ(fields.size(), 2u);
  EXPECT_EQ(fields[0].offset, 9u);
  EXPECT_EQ(fields[1].offset, 15u);
  EXPECT_TRUE(PrefixMessage(absl::OkStatus(), "f: ").ok());
}

TEST(FieldError, SpellingReplacesOnlyTheRecordedNames) {
  // "x.y" also stands in the free text after the recorded name: it stays.
  const absl::Status s = FieldMessage().Field("x.y").Text(": x.y and ").Field("z.w").Text(" end").Status();
  const absl::Status spelled = SpellFields(s, Upper);
  EXPECT_EQ(spelled.message(), "X-Y: x.y and Z-W end");
  // The spelled names are recorded in turn, so spelling again is well defined.
  const std::vector<NamedField> fields = NamedFields(spelled);
  ASSERT_EQ(fields.size(), 2u);
  EXPECT_EQ(fields[0].name, "X-Y");
  EXPECT_EQ(fields[1].name, "Z-W");
  EXPECT_EQ(fields[1].offset, 13u);
  // A name spelled longer or shorter moves what follows.
  const absl::Status longer = SpellFields(s, [](absl::string_view n) { return "--" + std::string(n) + "-flag"; });
  EXPECT_EQ(longer.message(), "--x.y-flag: x.y and --z.w-flag end");
}

TEST(FieldError, StatusesWithoutNamesAreReturnedAsTheyAre) {
  const absl::Status plain = absl::InvalidArgumentError("step.solid: written by hand");
  EXPECT_TRUE(NamedFields(plain).empty());
  EXPECT_EQ(SpellFields(plain, Upper), plain);
  EXPECT_TRUE(SpellFields(absl::OkStatus(), Upper).ok());
}

TEST(FieldError, APayloadThatDoesNotMatchItsMessageIsIgnored) {
  absl::Status s = absl::InvalidArgumentError("short");
  s.SetPayload(kFieldPayload, absl::Cord("0,step.solid;99,x;abc,y;2,or"));
  const std::vector<NamedField> fields = NamedFields(s);
  ASSERT_EQ(fields.size(), 1u);  // only "or" at offset 2 stands where it says
  EXPECT_EQ(fields[0].name, "or");
  EXPECT_EQ(SpellFields(s, Upper).message(), "shORt");
}

TEST(FieldError, TheEncodedNamesSurviveARoundTrip) {
  const absl::Status s = PrefixMessage(FieldError("step.deflection", "too fine"), "p.stp: ");
  const absl::Status copy = WithEncodedFields(absl::Status(s.code(), s.message()), EncodedFields(s));
  EXPECT_EQ(SpellFields(copy, Upper).message(), "p.stp: STEP-DEFLECTION: too fine");
  EXPECT_TRUE(EncodedFields(absl::InvalidArgumentError("x")).empty());
}

}  // namespace
}  // namespace sp
