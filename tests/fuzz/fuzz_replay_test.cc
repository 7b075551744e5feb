// Replays, through the same functions the libFuzzer targets call (fuzz/fuzz_entry_points.h),
// every input kept in tests/data/fuzz/<target>/ (crashes the fuzzers found, and hostile inputs
// written by hand) and the seed corpus in fuzz/corpus/<target>/, plus deterministic truncations
// and byte flips of the example parts. Each entry point aborts on a broken invariant, so a
// regression fails the test binary.
#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "core/mesh/mesh_reader.h"
#include "fuzz/fuzz_entry_points.h"
#include "gtest/gtest.h"

namespace sp::fuzz {
namespace {

namespace fs = std::filesystem;

using Entry = void (*)(const uint8_t*, size_t);

void Stl(const uint8_t* d, size_t n) { FuzzMeshFile(MeshFormat::kStl, d, n); }
void Obj(const uint8_t* d, size_t n) { FuzzMeshFile(MeshFormat::kObj, d, n); }
void Ply(const uint8_t* d, size_t n) { FuzzMeshFile(MeshFormat::kPly, d, n); }
void Off(const uint8_t* d, size_t n) { FuzzMeshFile(MeshFormat::kOff, d, n); }

struct Target {
  const char* name;
  Entry entry;
};

constexpr Target kTargets[] = {
    {"stl_ascii", Stl},
    {"stl_binary", FuzzBinaryStlBody},
    {"obj", Obj},
    {"ply", Ply},
    {"off", Off},
    {"mhp_json", FuzzMhpJson},
    {"plan_request", FuzzPlanRequest},
    {"step", FuzzStepFile},
    {"threemf", Fuzz3mfFile},
};

std::string ReadAll(const fs::path& path) {
  absl::StatusOr<std::string> bytes = ReadFileBytes(path.string());
  EXPECT_TRUE(bytes.ok()) << bytes.status();
  return bytes.ok() ? *bytes : std::string();
}

void Feed(Entry entry, const std::string& bytes) {
  entry(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size());
}

TEST(FuzzReplay, EveryKeptInputOfEveryTargetIsHandled) {
  const fs::path root = fs::path(SP_SOURCE_DIR) / "tests/data/fuzz";
  int replayed = 0;
  for (const Target& target : kTargets) {
    const fs::path dir = root / target.name;
    ASSERT_TRUE(fs::is_directory(dir)) << dir << " is missing";
    std::vector<fs::path> files;
    for (const auto& entry : fs::directory_iterator(dir)) files.push_back(entry.path());
    std::sort(files.begin(), files.end());
    EXPECT_FALSE(files.empty()) << dir << " has no input";
    for (const fs::path& file : files) {
      SCOPED_TRACE(file.string());
      Feed(target.entry, ReadAll(file));
      ++replayed;
    }
  }
  EXPECT_GE(replayed, 7);
}

// The seed corpus kept from long fuzzing runs (fuzz/corpus/<target>/, scripts/fuzz.sh): inputs
// that reached new coverage once, so the readers' rarer paths stay exercised in every build.
TEST(FuzzReplay, TheKeptSeedCorpusIsHandled) {
  const fs::path root = fs::path(SP_SOURCE_DIR) / "fuzz/corpus";
  int replayed = 0;
  for (const Target& target : kTargets) {
    const fs::path dir = root / target.name;
    if (!fs::is_directory(dir)) continue;
    std::vector<fs::path> files;
    for (const auto& entry : fs::directory_iterator(dir)) files.push_back(entry.path());
    std::sort(files.begin(), files.end());
    for (const fs::path& file : files) {
      SCOPED_TRACE(file.string());
      Feed(target.entry, ReadAll(file));
      ++replayed;
    }
  }
  EXPECT_GT(replayed, 0) << root << " holds no input";
}

// A few thousand cheap mutations of the real parts, so the invariants are also checked by the
// sanitizer builds of CI that have no clang: every prefix length on a coarse grid and random
// byte flips, with a fixed seed.
void Mutate(Entry entry, const std::string& original, uint32_t seed) {
  std::mt19937 rng(seed);
  const size_t step = std::max<size_t>(1, original.size() / 97);
  for (size_t len = 0; len < original.size(); len += step) Feed(entry, original.substr(0, len));
  const std::string head = original.substr(0, std::min<size_t>(original.size(), 20000));
  for (int trial = 0; trial < 60; ++trial) {
    std::string bytes = head;
    const int flips = 1 + static_cast<int>(rng() % 8);
    for (int k = 0; k < flips && !bytes.empty(); ++k) {
      bytes[rng() % bytes.size()] = static_cast<char>(rng() & 0xff);
    }
    Feed(entry, bytes);
  }
}

TEST(FuzzReplay, TruncatedAndFlippedExamplePartsAreHandled) {
  const fs::path examples = fs::path(SP_SOURCE_DIR) / "examples";
  const std::string stl = ReadAll(examples / "bracket_idler_riser.stl");
  ASSERT_GT(stl.size(), 84u);
  Mutate(Stl, stl, 1);
  Mutate(FuzzBinaryStlBody, stl.substr(84), 2);
  Mutate(Obj, ReadAll(examples / "fandisk.obj"), 3);
}

// OpenCASCADE reads each STEP input in milliseconds to a second, so fewer mutations: cuts at
// eight places and eight files with flipped bytes in the entity section.
TEST(FuzzReplay, TruncatedAndFlippedStepFilesAreHandled) {
  const std::string step = ReadAll(fs::path(SP_SOURCE_DIR) / "tests/data/step/l_bracket_caxif.stp");
  ASSERT_GT(step.size(), 1000u);
  std::mt19937 rng(4);
  for (int k = 1; k <= 8; ++k) Feed(FuzzStepFile, step.substr(0, step.size() * k / 9));
  for (int trial = 0; trial < 8; ++trial) {
    std::string bytes = step;
    for (int k = 0; k < 4; ++k) bytes[800 + rng() % (bytes.size() - 800)] = static_cast<char>(rng() & 0xff);
    Feed(FuzzStepFile, bytes);
  }
}

}  // namespace
}  // namespace sp::fuzz
