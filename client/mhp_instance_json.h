// Parses the MHP instance JSON that `setup-planner mhp` reads (the MHP stage of docs/MHP.md,
// Tang & Liu 2005, §4): {"normals": [[x,y,z], ...], "weights": [w, ...], "duals": [null |
// [[hx,hy,hz], ...], ...]}. Shared by the CLI and the fuzzer (fuzz/mhp_json_fuzzer.cc).
#ifndef SETUP_PLANNER_CLIENT_MHP_INSTANCE_JSON_H_
#define SETUP_PLANNER_CLIENT_MHP_INSTANCE_JSON_H_

#include <string>

#include "absl/status/statusor.h"
#include "core/mhp/mhp.h"

namespace sp::cli {

// `text` is the file's bytes, `path` prefixes whole-document errors. Normals are normalised;
// weights default to 1; a null dual is the normal's hemisphere. Errors are InvalidArgument naming
// the field and index ("normals[3]: zero vector", "weights: length 2 differs from normals length
// 3") or ValidateMhpInstance's. Never throws.
absl::StatusOr<MhpInstance> ParseMhpInstanceJson(const std::string& text, const std::string& path);

}  // namespace sp::cli

#endif  // SETUP_PLANNER_CLIENT_MHP_INSTANCE_JSON_H_
