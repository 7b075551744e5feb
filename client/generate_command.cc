// `setup-planner generate PART OUT_FILE [--resolution N] [--slot-width W]`
#include <cstdio>

#include "absl/strings/str_join.h"
#include "client/args.h"
#include "client/command.h"
#include "core/mesh/mesh_writer.h"
#include "core/mesh/part_generators.h"

namespace sp::cli {

int RunGenerate(const CommandArgs& argv) {
  auto args = Args::Parse(argv, {{"resolution", "slot-width"}, {}});
  if (!args.ok()) return ReportError("generate", args.status());
  if (args->positional().size() != 2) {
    return ReportError(
        "generate", absl::InvalidArgumentError("expected PART OUT_FILE; parts: " + absl::StrJoin(PartNames(), ", ")));
  }
  PartOptions options;
  auto res = args->GetInt("resolution", options.resolution);
  if (!res.ok()) return ReportError("generate", res.status());
  auto width = args->GetDouble("slot-width", options.slot_width);
  if (!width.ok()) return ReportError("generate", width.status());
  options.resolution = static_cast<int>(*res);
  options.slot_width = *width;
  auto mesh = MakePart(args->positional()[0], options);
  if (!mesh.ok()) return ReportError("generate", mesh.status());
  const absl::Status written = WriteMeshFile(args->positional()[1], *mesh);
  if (!written.ok()) return ReportError("generate", written);
  std::printf("wrote %s: %zu faces\n", args->positional()[1].c_str(), mesh->faces.size());
  return 0;
}

}  // namespace sp::cli
