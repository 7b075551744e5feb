// `setup-planner plan MESH --tool-radius R [options]`: the main job, in-process or through a server.
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <iostream>
#include <limits>
#include <mutex>

#include "absl/strings/str_cat.h"
#include "app/plan_part.h"
#include "client/args.h"
#include "client/command.h"
#include "client/grpc_remote.h"
#include "client/part_options.h"
#include "client/plan_json.h"
#include "client/server_options.h"
#include "client/tool_options.h"
#include "core/cad/load_part.h"
#include "core/common/status_macros.h"
#include "core/mesh/mesh_writer.h"
#include "core/render/cad_face_colors.h"
#include "core/render/plan_render.h"

namespace sp::cli {
namespace {

// A one-line progress bar on stderr, redrawn in place; only when stderr is a terminal.
class TerminalProgress : public Progress {
 public:
  void Report(const std::string& stage, double fraction) override {
    std::lock_guard<std::mutex> lock(mutex_);
    const int width = 30;
    const int filled = static_cast<int>(fraction * width + 0.5);
    std::fprintf(stderr, "\r%-12s [%s%s] %3d%%", stage.c_str(), std::string(filled, '#').c_str(),
                 std::string(width - filled, ' ').c_str(), static_cast<int>(fraction * 100 + 0.5));
    std::fflush(stderr);
  }
  ~TerminalProgress() override { std::fprintf(stderr, "\r%60s\r", ""); }

 private:
  std::mutex mutex_;
};

absl::StatusOr<PlanOptions> ParsePlanOptions(const Args& args) {
  PlanOptions o;
  auto number = [&](const char* name, double fallback) { return args.GetDouble(name, fallback); };
  // Integers that fit an int; ranges are ValidatePlanOptions' business.
  auto integer = [&](const char* name, int64_t fallback) -> absl::StatusOr<int64_t> {
    absl::StatusOr<int64_t> v = args.GetInt(name, fallback);
    if (v.ok() && (*v < std::numeric_limits<int>::min() || *v > std::numeric_limits<int>::max())) {
      return absl::InvalidArgumentError(absl::StrCat("--", name, ": ", *v, " does not fit a 32-bit integer"));
    }
    return v;
  };
  absl::StatusOr<double> d;
  absl::StatusOr<int64_t> i;
  SP_ASSIGN_OR_RETURN(o.tool, ParseToolOptions(args));
  if (!(d = number("stepover", 0)).ok()) return d.status();
  o.stepover = *d;
  // Ranges are checked by ValidatePlanOptions (core/plan/plan_options.h), the one validator the
  // server and the pipeline use too; here only what the flags' syntax decides.
  if (args.Get("setups", "") == "auto") {
    o.auto_setups = true;
  } else {
    if (!(i = integer("setups", o.setups)).ok()) return i.status();
    o.setups = static_cast<int>(*i);
  }
  if (!(i = integer("alternatives", 0)).ok()) return i.status();
  o.alternatives = static_cast<int>(*i);
  if (!(i = integer("clusters", 0)).ok()) return i.status();
  o.clusters = static_cast<int>(*i);
  if (!(i = integer("directions", 0)).ok()) return i.status();
  o.directions = static_cast<int>(*i);
  if (!(i = integer("samples", 0)).ok()) return i.status();
  o.samples = static_cast<int>(*i);
  if (!(i = args.GetInt("seed", 1)).ok()) return i.status();
  o.seed = static_cast<uint64_t>(*i);
  const std::string method = args.Get("cluster-method", "kmeans");
  if (method == "kmeans") {
    o.cluster_method = ClusterMethod::kKMeans;
  } else if (method == "grid") {
    o.cluster_method = ClusterMethod::kGeodesicGrid;
  } else {
    return absl::InvalidArgumentError(absl::StrCat("--cluster-method: '", method, "' (expected kmeans or grid)"));
  }
  const std::string algorithm = args.Get("algorithm", "sweep");
  if (algorithm == "sweep") {
    o.algorithm = MhpAlgorithm::kSweep;
  } else if (algorithm == "brute") {
    o.algorithm = MhpAlgorithm::kBruteForce;
  } else {
    return absl::InvalidArgumentError(absl::StrCat("--algorithm: '", algorithm, "' (expected sweep or brute)"));
  }
  o.refine = !args.Has("no-refine");
  SP_RETURN_IF_ERROR(ValidatePlanOptions(o));
  return o;
}

}  // namespace

int RunPlan(const CommandArgs& argv) {
  OptionSpec spec{{"setups", "clusters", "cluster-method", "directions", "samples", "seed", "stepover", "algorithm",
                   "alternatives", "json", "ply", "png", "html", "color-by", "timeout"},
                  {"no-refine"}};
  spec.with_value.insert(ToolOptionsWithValue().begin(), ToolOptionsWithValue().end());
  spec.with_value.insert(ServerOptionsWithValue().begin(), ServerOptionsWithValue().end());
  spec.with_value.insert(PartOptionsWithValue().begin(), PartOptionsWithValue().end());
  spec.switches.insert(PartOptionSwitches().begin(), PartOptionSwitches().end());
  auto args = Args::Parse(argv, spec);
  if (!args.ok()) return ReportError("plan", args.status());
  if (args->positional().size() != 1) {
    return ReportError("plan", absl::InvalidArgumentError("expected exactly one MESH file"));
  }
  const std::string path = args->positional()[0];
  auto options = ParsePlanOptions(*args);
  if (!options.ok()) return ReportError("plan", options.status());
  auto load = ParsePartLoadOptions(*args);
  if (!load.ok()) return ReportError("plan", load.status());
  auto format = MeshFormatFromPath(path);
  if (!format.ok()) return ReportError("plan", format.status());
  const std::string color_by = args->Get("color-by", "setup");
  if (color_by != "setup" && color_by != "cad-face") {
    return ReportError(
        "plan", absl::InvalidArgumentError(absl::StrCat("--color-by: '", color_by, "' (expected setup or cad-face)")));
  }
  if (color_by == "cad-face" && *format != MeshFormat::kStep) {
    return ReportError("plan", absl::InvalidArgumentError(
                                   absl::StrCat("--color-by cad-face: ", path, " has no B-rep faces (only STEP has)")));
  }
  auto server = ParseServerConnection(*args);
  if (!server.ok()) return ReportError("plan", server.status());
  auto timeout = args->GetDouble("timeout", 0.0);
  if (!timeout.ok()) return ReportError("plan", timeout.status());
  // A negative timeout is a mistake, not "no deadline" (docs/ERRORS.md).
  if (*timeout < 0) {
    return ReportError("plan", absl::InvalidArgumentError(absl::StrCat(
                                   "--timeout: ", *timeout, " must be a finite number of seconds >= 0 (0 = none)")));
  }

  std::unique_ptr<TerminalProgress> progress;
  if (::isatty(STDERR_FILENO)) progress = std::make_unique<TerminalProgress>();
  absl::StatusOr<SetupPlan> plan;
  // With --server the file is streamed unparsed and the server reads it; the mesh is read here
  // only to draw --ply / --png / --html, after the plan (--timeout covers the upload and the plan).
  // What the reader found (format, unit, solids, B-rep faces) comes from the server then.
  absl::StatusOr<LoadedPart> part = absl::UnknownError("not loaded");
  PartSource source;                     // from the server, or from the local reader below
  std::vector<CadFaceResult> cad_faces;  // STEP: per B-rep face, from the server or computed below
  if (args->Has("server")) {
    plan = grpc_remote::PlanViaServer(*server, path, *load, *options, progress.get(), *timeout, &cad_faces, &source);
  } else {
    part = LoadPartFile(path, *load);
    if (!part.ok()) return ReportError("plan", part.status());
    StopToken stop;
    if (*timeout > 0) {
      stop.SetDeadline(StopToken::Clock::now() +
                       std::chrono::duration_cast<StopToken::Clock::duration>(std::chrono::duration<double>(*timeout)));
    }
    absl::StatusOr<app::PartPlan> planned = app::PlanPart(*part, *options, stop, progress.get());
    if (planned.ok()) {
      plan = std::move(planned->plan);
      cad_faces = std::move(planned->cad_faces);
    } else {
      plan = planned.status();
    }
  }
  progress.reset();
  if (!plan.ok()) return ReportError("plan", plan.status());
  if ((args->Has("ply") || args->Has("png") || args->Has("html")) && !part.ok()) {
    part = LoadPartFile(path, *load);
    if (!part.ok()) return ReportError("plan", part.status());
  }
  if (!args->Has("server")) source = part->source;
  const std::vector<int32_t>& triangle_cad_face = source.triangle_face;
  const LoadedMesh* loaded = part.ok() ? &part->loaded : nullptr;

  const std::string json_target = args->Get("json");
  if (!json_target.empty()) {
    auto document = [&](SplicedArrays* arrays) {
      nlohmann::json j = PlanJson(*plan, *options, arrays);
      j["file"] = path;
      j["source"] = PartSourceJson(source);
      if (!triangle_cad_face.empty()) {
        j["cad_faces"] = CadFacesJson(cad_faces);
        j["triangle_cad_face"] =
            arrays != nullptr ? arrays->Hold(triangle_cad_face) : nlohmann::json(triangle_cad_face);
      }
      return j;
    };
    std::string text;
    SplicedArrays arrays;
    if (!arrays.Dump(document(&arrays), &text)) text = document(nullptr).dump(1);
    text += "\n";
    if (json_target == "-") {
      std::cout << text;
    } else if (absl::Status s = WriteFileBytes(json_target, text); !s.ok()) {
      return ReportError("plan", s);
    }
  }
  RenderOptions render;
  if (color_by == "cad-face") render.face_colors = CadFaceColors(triangle_cad_face);
  if (args->Has("ply")) {
    if (absl::Status s = WritePlanPly(args->Get("ply"), loaded->mesh, *plan, render.face_colors); !s.ok()) {
      return ReportError("plan", s);
    }
  }
  if (args->Has("png")) {
    auto image = RenderPlan(loaded->mesh, *plan, render);
    if (!image.ok()) return ReportError("plan", image.status());
    if (absl::Status s = WritePng(args->Get("png"), *image); !s.ok()) return ReportError("plan", s);
  }
  if (args->Has("html")) {
    auto html = app::PlanPage(*loaded, source, *plan, *options, path);
    if (!html.ok()) return ReportError("plan", html.status());
    if (absl::Status s = WriteFileBytes(args->Get("html"), *html); !s.ok()) return ReportError("plan", s);
  }
  if (json_target != "-") {
    std::cout << PartSourceSummary(source) << PlanSummary(*plan, *options, path) << CadFacesSummary(cad_faces);
  }
  return 0;
}

}  // namespace sp::cli
