#include "server/planner_service.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <deque>
#include <exception>
#include <mutex>
#include <utility>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "api/plan_convert.h"
#include "api/status_convert.h"
#include "core/common/status_macros.h"

namespace sp::server {
namespace {

namespace v1 = ::setupplanner::v1;
using SteadyClock = std::chrono::steady_clock;

// gRPC reports the call's deadline on the system clock (max() = none); the stop token runs on the
// steady clock, so carry over the remaining time. Deadlines beyond a year are treated as none to
// keep the addition far from overflow.
void ApplyDeadline(const grpc::CallbackServerContext& context, const StopToken& stop) {
  const auto deadline = context.deadline();
  if (deadline == std::chrono::system_clock::time_point::max()) return;
  const auto remaining = deadline - std::chrono::system_clock::now();
  if (remaining > std::chrono::hours(24 * 365)) return;
  stop.SetDeadline(SteadyClock::now() + std::chrono::duration_cast<SteadyClock::duration>(remaining));
}

double MillisecondsSince(SteadyClock::time_point start) {
  return std::chrono::duration<double, std::milli>(SteadyClock::now() - start).count();
}

// Runs `body`, turning any exception into INTERNAL so a bug in one request cannot take the
// server down (the core itself reports failures as statuses).
template <typename Body>
absl::Status Guarded(const char* method, Body&& body) {
  try {
    return body();
  } catch (const std::exception& e) {
    return absl::InternalError(absl::StrCat(method, ": internal error: ", e.what()));
  } catch (...) {
    return absl::InternalError(absl::StrCat(method, ": internal error (unknown exception)"));
  }
}

const absl::Status& OverLimit() {
  static const absl::Status* kStatus = new absl::Status(absl::ResourceExhaustedError(
      "the server is already running its maximum number of plans (--max-concurrent); retry "
      "later or on another replica"));
  return *kStatus;
}

// What each request contributes to its log line.
struct RequestRecord {
  const char* method;
  std::string peer;
  SteadyClock::time_point start = SteadyClock::now();
  int64_t request_bytes = -1;
  int64_t faces = -1;
};

std::string LogLine(const RequestRecord& r, const absl::Status& status) {
  std::string line =
      absl::StrFormat("%s peer=%s bytes=%d faces=%d status=%s ms=%.1f", r.method, r.peer, r.request_bytes, r.faces,
                      absl::StatusCodeToString(status.code()), MillisecondsSince(r.start));
  if (!status.ok()) absl::StrAppend(&line, " message=\"", status.message(), "\"");
  return line;
}

// Unary Plan / SolveMhp: admitted on the gRPC thread, computed on a worker, finished from there.
class UnaryReactor final : public grpc::ServerUnaryReactor {
 public:
  using Work = std::function<absl::Status(const StopToken&, RequestRecord*)>;

  UnaryReactor(PlannerService* service, grpc::CallbackServerContext* context, const char* method, Work work)
      : service_(service), work_(std::move(work)) {
    record_.method = method;
    record_.peer = context->peer();
    if (!service_->TryAdmit()) {
      FinishAndLog(OverLimit());
      return;
    }
    ApplyDeadline(*context, stop_);
    service_->pool().Submit([this] { Run(); });
  }

  void OnCancel() override { stop_.RequestStop(); }
  void OnDone() override { delete this; }

 private:
  void Run() {
    absl::Status status = stop_.Check();
    if (status.ok()) status = Guarded(record_.method, [&] { return work_(stop_, &record_); });
    service_->Release();
    FinishAndLog(status);  // last use of `this`: OnDone may delete it at once
  }

  void FinishAndLog(const absl::Status& status) {
    service_->Log(LogLine(record_, status));
    Finish(api::ToGrpcStatus(status));
  }

  PlannerService* service_;
  Work work_;
  StopToken stop_;
  RequestRecord record_;
};

// StreamPlan: the worker queues progress events and the result; at most one write is in flight;
// Finish follows the last write, once the worker is done. Consecutive progress of one stage
// coalesces into the newest fraction, so a slow reader costs one queued event per stage at most.
class StreamReactor final : public grpc::ServerWriteReactor<v1::PlanEvent>, public Progress {
 public:
  StreamReactor(PlannerService* service, grpc::CallbackServerContext* context, const v1::PlanRequest* request)
      : service_(service), request_(request) {
    record_.method = "StreamPlan";
    record_.peer = context->peer();
    if (!service_->TryAdmit()) {
      final_status_ = OverLimit();
      work_done_ = true;
      Act(NextAction());
      return;
    }
    ApplyDeadline(*context, stop_);
    service_->pool().Submit([this] { Run(); });
  }

  // Progress, called by the pipeline on the worker thread.
  void Report(const std::string& stage, double fraction) override {
    fraction = std::clamp(fraction, 0.0, 1.0);
    Action action;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (broken_) return;
      if (!pending_.empty() && pending_.back().has_progress() && pending_.back().progress().stage() == stage) {
        v1::PlanProgress* p = pending_.back().mutable_progress();
        p->set_fraction(std::max(p->fraction(), fraction));
      } else {
        const bool same_as_sent = last_stage_ == stage;
        v1::PlanEvent event;
        event.mutable_progress()->set_stage(stage);
        event.mutable_progress()->set_fraction(same_as_sent ? std::max(last_fraction_, fraction) : fraction);
        pending_.push_back(std::move(event));
      }
      last_stage_ = stage;
      last_fraction_ = pending_.back().progress().fraction();
      action = NextAction();
    }
    Act(action);
  }

  void OnWriteDone(bool ok) override {
    Action action;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      write_in_flight_ = false;
      if (!ok) {
        // The client is gone: stop the work; Finish still follows once the worker is done.
        broken_ = true;
        pending_.clear();
        stop_.RequestStop();
      }
      action = NextAction();
    }
    Act(action);
  }

  void OnCancel() override { stop_.RequestStop(); }
  void OnDone() override { delete this; }

 private:
  enum class Action { kNone, kWrite, kFinish };

  void Run() {
    v1::PlanResponse response;
    absl::Status status = stop_.Check();
    if (status.ok()) {
      status = Guarded("StreamPlan", [&] {
        record_.request_bytes = static_cast<int64_t>(request_->ByteSizeLong());
        return service_->RunPlan(*request_, stop_, this, &response, &record_.faces);
      });
    }
    service_->Release();
    Action action;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (status.ok() && !broken_) {
        v1::PlanEvent event;
        *event.mutable_result() = std::move(response);
        pending_.push_back(std::move(event));
      }
      final_status_ = status;
      work_done_ = true;
      action = NextAction();
    }
    Act(action);  // last use of `this` on the worker
  }

  // With mutex_ held: start the next write, or Finish when everything is written.
  Action NextAction() {
    if (finished_ || write_in_flight_) return Action::kNone;
    if (!pending_.empty() && !broken_) {
      in_flight_ = std::move(pending_.front());
      pending_.pop_front();
      write_in_flight_ = true;
      return Action::kWrite;
    }
    if (!work_done_) return Action::kNone;
    finished_ = true;
    if (broken_ && final_status_.ok()) {
      final_status_ = absl::CancelledError("the client stopped reading the stream");
    }
    return Action::kFinish;
  }

  // Outside mutex_, so a reaction that gRPC runs inline cannot deadlock on it.
  void Act(Action action) {
    if (action == Action::kWrite) {
      StartWrite(&in_flight_);
    } else if (action == Action::kFinish) {
      service_->Log(LogLine(record_, final_status_));
      Finish(api::ToGrpcStatus(final_status_));
    }
  }

  PlannerService* service_;
  const v1::PlanRequest* request_;
  StopToken stop_;
  RequestRecord record_;

  std::mutex mutex_;
  std::deque<v1::PlanEvent> pending_;
  v1::PlanEvent in_flight_;
  std::string last_stage_;
  double last_fraction_ = 0.0;
  bool write_in_flight_ = false;
  bool work_done_ = false;
  bool broken_ = false;
  bool finished_ = false;
  absl::Status final_status_;
};

}  // namespace

PlannerService::PlannerService(PlannerBackend backend, ServiceOptions options)
    : backend_(std::move(backend)), options_(std::move(options)) {
  SP_CHECK(backend_.plan != nullptr && backend_.validate != nullptr);
  SP_CHECK(options_.max_concurrent >= 1);
  pool_ =
      std::make_unique<WorkerPool>(options_.worker_threads > 0 ? options_.worker_threads : WorkerPool::DefaultSize());
}

PlannerService::~PlannerService() = default;

bool PlannerService::TryAdmit() {
  if (admitted_.fetch_add(1) >= options_.max_concurrent) {
    admitted_.fetch_sub(1);
    return false;
  }
  return true;
}

void PlannerService::Release() { admitted_.fetch_sub(1); }

void PlannerService::Log(const std::string& line) const {
  if (options_.log) {
    options_.log(line);
  } else {
    // One fprintf per line: stderr is unbuffered, so concurrent lines do not interleave.
    std::fprintf(stderr, "setup-planner-server: %s\n", line.c_str());
  }
}

absl::Status PlannerService::RunPlan(const v1::PlanRequest& request, const StopToken& stop, Progress* progress,
                                     v1::PlanResponse* response, int64_t* faces) const {
  *faces = api::RequestFaceCount(request.mesh());
  PartLoadOptions load;
  SP_ASSIGN_OR_RETURN(load.mesh, api::LoadOptionsFromProto(request.load()));
  SP_ASSIGN_OR_RETURN(load.step, api::StepOptionsFromProto(request.load()));
  load.step_in_child = options_.step_in_child;
  load.step_worker = options_.step_worker;
  SP_ASSIGN_OR_RETURN(PlanOptions options, api::PlanOptionsFromProto(request.tool(), request.options()));
  if (progress != nullptr) progress->Report("load", 0.0);
  SP_ASSIGN_OR_RETURN(LoadedPart part, api::LoadRequestPart(request.mesh(), load, options_.max_faces, stop));
  const LoadedMesh& mesh = part.loaded;
  *faces = static_cast<int64_t>(mesh.mesh.faces.size());
  if (progress != nullptr) progress->Report("load", 1.0);
  SP_RETURN_IF_ERROR(stop.Check());
  SP_RETURN_IF_ERROR(backend_.validate(options, mesh));
  if (request.html_page() && !backend_.render_page) {
    return absl::UnimplementedError("html_page: this server was built without the page generator");
  }
  SP_ASSIGN_OR_RETURN(SetupPlan plan, backend_.plan(mesh, options, stop, progress));
  if (request.html_page()) {
    const bool named = request.mesh().has_file() && !request.mesh().file().name().empty();
    SP_ASSIGN_OR_RETURN(*response->mutable_html_page(),
                        backend_.render_page(mesh, plan, options, named ? request.mesh().file().name() : "mesh"));
  }
  api::SetupPlanToProto(plan, response->mutable_plan());
  if (part.source.has_cad_faces()) {
    SP_ASSIGN_OR_RETURN(const std::vector<CadFaceResult> cad_faces,
                        CadFaceResults(mesh.mesh, plan.face_setup, static_cast<int32_t>(plan.setups.size()),
                                       part.source.triangle_face, part.source.face_count));
    api::CadFacesToProto(cad_faces, part.source.triangle_face, response->mutable_plan());
  }
  api::MeshSummaryToProto(mesh, response->mutable_mesh());
  api::PartSourceToProto(part.source, response->mutable_mesh());
  return absl::OkStatus();
}

grpc::ServerUnaryReactor* PlannerService::Plan(grpc::CallbackServerContext* context, const v1::PlanRequest* request,
                                               v1::PlanResponse* response) {
  return new UnaryReactor(this, context, "Plan",
                          [this, request, response](const StopToken& stop, RequestRecord* record) {
                            record->request_bytes = static_cast<int64_t>(request->ByteSizeLong());
                            return RunPlan(*request, stop, nullptr, response, &record->faces);
                          });
}

grpc::ServerWriteReactor<v1::PlanEvent>* PlannerService::StreamPlan(grpc::CallbackServerContext* context,
                                                                    const v1::PlanRequest* request) {
  return new StreamReactor(this, context, request);
}

grpc::ServerUnaryReactor* PlannerService::SolveMhp(grpc::CallbackServerContext* context, const v1::MhpRequest* request,
                                                   v1::MhpResponse* response) {
  return new UnaryReactor(this, context, "SolveMhp",
                          [this, request, response](const StopToken& stop, RequestRecord* record) {
                            record->request_bytes = static_cast<int64_t>(request->ByteSizeLong());
                            if (!backend_.solve_mhp) {
                              return absl::UnimplementedError("SolveMhp: this server was built without the solver");
                            }
                            return backend_.solve_mhp(*request, stop, response);
                          });
}

}  // namespace sp::server
