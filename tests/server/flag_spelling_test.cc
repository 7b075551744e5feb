// The server accepts its documented hyphenated flag names (docs/DEPLOY.md) as well as Abseil's
// underscored ones; values are never rewritten.
#include "server/flag_spelling.h"

#include <string>
#include <vector>

#include "gtest/gtest.h"

namespace sp::testing {
namespace {

using Args = std::vector<std::string>;

TEST(FlagSpelling, HyphenatedNamesBecomeUnderscoredInBothForms) {
  EXPECT_EQ(server::UnderscoreFlagNames({"srv", "--max-message-mb", "64", "--shutdown-grace-seconds=20"}),
            (Args{"srv", "--max_message_mb", "64", "--shutdown_grace_seconds=20"}));
}

TEST(FlagSpelling, ValuesWithHyphensAreKept) {
  EXPECT_EQ(server::UnderscoreFlagNames({"srv", "--listen=my-host:50051", "--listen", "my-host:1"}),
            (Args{"srv", "--listen=my-host:50051", "--listen", "my-host:1"}));
}

TEST(FlagSpelling, UnderscoredNamesAndSingleDashAreAccepted) {
  EXPECT_EQ(server::UnderscoreFlagNames({"srv", "--max_faces=7", "-max-concurrent", "2"}),
            (Args{"srv", "--max_faces=7", "-max_concurrent", "2"}));
}

TEST(FlagSpelling, NegativeNumbersAndArgumentsAfterDoubleDashAreNotFlags) {
  EXPECT_EQ(server::UnderscoreFlagNames({"srv", "--workers", "-1", "--", "--not-a-flag"}),
            (Args{"srv", "--workers", "-1", "--", "--not-a-flag"}));
}

TEST(FlagSpelling, ProgramNameIsNeverRewritten) {
  EXPECT_EQ(server::UnderscoreFlagNames({"-setup-planner-server"}), (Args{"-setup-planner-server"}));
}

}  // namespace
}  // namespace sp::testing
