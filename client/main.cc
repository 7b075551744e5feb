// setup-planner: the command-line client. `setup-planner help` lists the subcommands.
#include <cstdio>
#include <cstring>
#include <functional>
#include <string>
#include <vector>

#include "app/memory/huge_page_heap.h"
#include "client/command.h"

namespace {

struct Subcommand {
  const char* name;
  const char* usage;
  std::function<int(const sp::cli::CommandArgs&)> run;
};

const std::vector<Subcommand>& Subcommands() {
  static const std::vector<Subcommand> kCommands = {
      {"plan",
       "plan MESH --tool-radius R [--setups K|auto] [--alternatives N] [--clusters m] [--directions D] [--samples W]\n"
       "       [--seed S] [--stepover s] [--json FILE|-] [--ply FILE] [--png FILE] [--html FILE]\n"
       "       [--server HOST:PORT [--tls-ca FILE] [--tls-cert FILE --tls-key FILE] [--token-file FILE]]\n"
       "       ...   plan the setups (docs/USAGE.md lists every option)",
       sp::cli::RunPlan},
      {"mesh-info", "mesh-info FILE [--weld-tolerance T] [--json]   validation report of a mesh", sp::cli::RunMeshInfo},
      {"generate", "generate PART OUT_FILE [--resolution N] [--slot-width W]   write a parametric test part",
       sp::cli::RunGenerate},
      {"mhp", "mhp INSTANCE.json [--algorithm sweep|brute] [--json]   solve one MHP instance", sp::cli::RunMhp},
      {"health",
       "health --server HOST:PORT [--service NAME] [--timeout S] [--tls-ca FILE] [--tls-cert FILE --tls-key FILE]\n"
       "       [--token-file FILE]   exit 0 only when SERVING",
       sp::cli::RunHealth},
      {"access",
       "access MESH --tool-radius R --direction x,y,z [--direction ...] [--tool-length L]\n"
       "      [--holder-radius H] [--weld-tolerance T] [--json]   per-face tool accessibility",
       sp::cli::RunAccess},
      {"visibility",
       "visibility MESH --tool-radius R --face I [--directions D] [--refine N] [--tool-length L]\n"
       "      [--holder-radius H] [--weld-tolerance T] [--json]   a face's visibility map and cone",
       sp::cli::RunVisibility},
  };
  return kCommands;
}

void PrintUsage(std::FILE* out) {
  std::fprintf(out, "usage: setup-planner COMMAND [ARGS]\n\ncommands:\n");
  for (const auto& c : Subcommands()) std::fprintf(out, "  %s\n", c.usage);
  std::fprintf(out, "\nExit codes: 0 success, 2 bad input or usage, 1 other failure.\n");
}

}  // namespace

int main(int argc, char** argv) {
  // First: whatever runs before this runs twice when the program re-executes itself.
  sp::ReexecWithHugePageHeap(argv);
  if (argc < 2) {
    PrintUsage(stderr);
    return 2;
  }
  const std::string name = argv[1];
  if (name == "help" || name == "--help" || name == "-h") {
    PrintUsage(stdout);
    return 0;
  }
  const sp::cli::CommandArgs args(argv + 2, argv + argc);
  for (const auto& c : Subcommands()) {
    if (name == c.name) return c.run(args);
  }
  std::fprintf(stderr, "setup-planner: unknown command '%s'\n\n", name.c_str());
  PrintUsage(stderr);
  return 2;
}
