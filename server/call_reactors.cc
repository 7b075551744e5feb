#include "server/call_reactors.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <deque>
#include <exception>
#include <mutex>
#include <optional>
#include <utility>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "api/status_convert.h"
#include "core/common/status_macros.h"
#include "server/plan_request.h"
#include "server/tls_credentials.h"
#include "server/upload_assembly.h"

namespace sp::server {
namespace {

namespace v1 = ::setupplanner::v1;
using SteadyClock = std::chrono::steady_clock;

// gRPC reports the call's deadline on the system clock (max() = none); the stop token runs on the
// steady clock, so carry over the remaining time. Deadlines beyond a year are treated as none to
// keep the addition far from overflow.
//
// StopMoment keeps when a call began to be stopped: its deadline, or the first cancel (the client's,
// or a stream whose client is gone), whichever came first. The log line reports how long the worker
// went on after it: the worker-free latency of docs/PERFORMANCE.md, "Cancellation".
class StopMoment {
 public:
  void SetDeadline(SteadyClock::time_point deadline) {
    deadline_.store(deadline.time_since_epoch().count(), std::memory_order_relaxed);
  }
  void Cancelled() {
    SteadyClock::rep none = kNone;
    cancelled_.compare_exchange_strong(none, SteadyClock::now().time_since_epoch().count());
  }
  // Milliseconds from the stop, or from `worker_began` if the stop came while the call waited for a
  // worker, to now; -1 when the call has not been stopped.
  double MsSinceStop(SteadyClock::time_point worker_began) const {
    const SteadyClock::rep now = SteadyClock::now().time_since_epoch().count();
    SteadyClock::rep since = cancelled_.load(std::memory_order_relaxed);
    const SteadyClock::rep deadline = deadline_.load(std::memory_order_relaxed);
    if (deadline != kNone && deadline <= now && (since == kNone || deadline < since)) since = deadline;
    if (since == kNone) return -1.0;
    since = std::max(since, worker_began.time_since_epoch().count());
    return std::chrono::duration<double, std::milli>(SteadyClock::duration(now - since)).count();
  }

 private:
  static constexpr SteadyClock::rep kNone = -1;
  std::atomic<SteadyClock::rep> deadline_{kNone};
  std::atomic<SteadyClock::rep> cancelled_{kNone};
};

void ApplyDeadline(const grpc::CallbackServerContext& context, const StopToken& stop, StopMoment* moment) {
  const auto deadline = context.deadline();
  if (deadline == std::chrono::system_clock::time_point::max()) return;
  const auto remaining = deadline - std::chrono::system_clock::now();
  if (remaining > std::chrono::hours(24 * 365)) return;
  const SteadyClock::time_point steady =
      SteadyClock::now() + std::chrono::duration_cast<SteadyClock::duration>(remaining);
  stop.SetDeadline(steady);
  moment->SetDeadline(steady);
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

// Unary Plan / SolveMhp: admitted on the gRPC thread, computed on a worker, finished from there.
class UnaryReactor final : public grpc::ServerUnaryReactor {
 public:
  UnaryReactor(CallShared* shared, grpc::CallbackServerContext* context, const char* method, UnaryWork work)
      : shared_(shared), work_(std::move(work)) {
    record_.method = method;
    record_.peer = context->peer();
    if (absl::Status admitted = shared_->Admit(*context, &record_); !admitted.ok()) {
      FinishAndLog(admitted);
      return;
    }
    ApplyDeadline(*context, stop_, &stop_moment_);
    shared_->Submit([this] { Run(); });
  }

  void OnCancel() override {
    stop_moment_.Cancelled();
    stop_.RequestStop();
  }
  void OnDone() override { delete this; }

 private:
  void Run() {
    const SteadyClock::time_point began = SteadyClock::now();
    absl::Status status = stop_.Check();
    if (status.ok()) status = Guarded(record_.method, [&] { return work_(stop_, &record_); });
    record_.stop_to_free_ms = stop_moment_.MsSinceStop(began);
    shared_->Release(record_);
    FinishAndLog(status);  // last use of `this`: OnDone may delete it at once
  }

  void FinishAndLog(const absl::Status& status) {
    shared_->Log(record_, status);
    Finish(api::ToGrpcStatus(status));
  }

  CallShared* shared_;
  UnaryWork work_;
  StopToken stop_;
  StopMoment stop_moment_;
  RequestRecord record_;
};

// The writing half of StreamPlan and UploadPlan: the worker queues progress events and the result;
// at most one write is in flight; Finish follows the last write, once the work is complete.
// Consecutive progress of one stage coalesces into the newest fraction, so a slow reader costs
// one queued event per stage at most. `Base` is the gRPC reactor type (write-only or bidi).
template <typename Base>
class PlanEventWriter : public Base, public Progress {
 public:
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
        // The client is gone: stop the work; Finish still follows once the work is complete.
        broken_ = true;
        pending_.clear();
        stop_moment_.Cancelled();
        stop_.RequestStop();
      }
      action = NextAction();
    }
    Act(action);
  }

  void OnCancel() override {
    stop_moment_.Cancelled();
    stop_.RequestStop();
  }
  void OnDone() override { delete this; }

 protected:
  PlanEventWriter(CallShared* shared, grpc::CallbackServerContext* context, const char* method) : shared_(shared) {
    record_.method = method;
    record_.peer = context->peer();
  }

  // Admits the call and carries its deadline over; false (and the call finished with the reason:
  // CallShared::Admit) when it may not run now.
  bool Admit(const grpc::CallbackServerContext& context) {
    if (absl::Status admitted = shared_->Admit(context, &record_); !admitted.ok()) {
      Complete(admitted, nullptr);
      return false;
    }
    admitted_ = true;
    ApplyDeadline(context, stop_, &stop_moment_);
    return true;
  }

  // Plans `request` on the calling worker, then completes the call with the result.
  void PlanAndComplete(const v1::PlanRequest& request) {
    WorkerBegins();
    v1::PlanResponse response;
    absl::Status status = stop_.Check();
    if (status.ok()) {
      status = Guarded(record_.method, [&] {
        const RequestLimits limits = LimitsOf(shared_->options(), over_face_limit_);
        return PlanRequest(shared_->backend(), limits, request, stop_, this, &response, &record_.faces);
      });
    }
    Complete(status, &response);
  }

  // The last act of the work: releases the admission, queues the result (when `status` is OK)
  // and lets Finish follow the writes. May delete `this`.
  void Complete(const absl::Status& status, v1::PlanResponse* response) {
    if (admitted_) {
      admitted_ = false;
      if (worker_began_) record_.stop_to_free_ms = stop_moment_.MsSinceStop(*worker_began_);
      shared_->Release(record_);
    }
    Action action;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (status.ok() && !broken_ && response != nullptr) {
        v1::PlanEvent event;
        *event.mutable_result() = std::move(*response);
        pending_.push_back(std::move(event));
      }
      final_status_ = status;
      work_done_ = true;
      action = NextAction();
    }
    Act(action);
  }

  // Called first on the worker that runs the call (once is enough; later calls keep the first).
  void WorkerBegins() {
    if (!worker_began_) worker_began_ = SteadyClock::now();
  }

  CallShared* shared_;
  StopToken stop_;
  StopMoment stop_moment_;
  std::optional<SteadyClock::time_point> worker_began_;
  RequestRecord record_;
  absl::StatusCode over_face_limit_ = absl::StatusCode::kInvalidArgument;

 private:
  enum class Action { kNone, kWrite, kFinish };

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
      this->StartWrite(&in_flight_);
    } else if (action == Action::kFinish) {
      shared_->Log(record_, final_status_);
      this->Finish(api::ToGrpcStatus(final_status_));
    }
  }

  bool admitted_ = false;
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

class StreamPlanReactor final : public PlanEventWriter<grpc::ServerWriteReactor<v1::PlanEvent>> {
 public:
  StreamPlanReactor(CallShared* shared, grpc::CallbackServerContext* context, const v1::PlanRequest* request)
      : PlanEventWriter(shared, context, "StreamPlan"), request_(request) {
    if (!Admit(*context)) return;
    shared_->Submit([this] {
      record_.request_bytes = static_cast<int64_t>(request_->ByteSizeLong());
      PlanAndComplete(*request_);  // last use of `this` on the worker
    });
  }

 private:
  const v1::PlanRequest* request_;
};

// Reads on gRPC's threads only copy bytes into the assembly; the digest, the decoding and the
// plan run on a worker once the client has closed its side.
class UploadPlanReactor final : public PlanEventWriter<grpc::ServerBidiReactor<v1::UploadRequest, v1::PlanEvent>> {
 public:
  UploadPlanReactor(CallShared* shared, grpc::CallbackServerContext* context)
      : PlanEventWriter(shared, context, "UploadPlan"),
        assembly_(shared->options().max_upload_bytes, shared->options().max_faces) {
    over_face_limit_ = absl::StatusCode::kResourceExhausted;
    if (!Admit(*context)) return;
    StartRead(&incoming_);
  }

  void OnReadDone(bool ok) override {
    if (!ok) {
      // The client closed its side (or the call broke: the stop token then says so).
      shared_->Submit([this] { Run(); });
      return;
    }
    absl::Status status = assembly_.Add(&incoming_);
    record_.request_bytes = assembly_.received();
    if (!status.ok()) {
      Complete(status, nullptr);  // no further read: Finish ends the call
      return;
    }
    StartRead(&incoming_);
  }

 private:
  void Run() {
    WorkerBegins();
    absl::Status status = stop_.Check();
    absl::StatusOr<v1::PlanRequest> request = absl::UnknownError("unset");
    if (status.ok()) {
      status = Guarded("UploadPlan", [&] {
        request = assembly_.Finish();
        return request.status();
      });
    }
    if (!status.ok()) {
      Complete(status, nullptr);
      return;
    }
    PlanAndComplete(*request);  // last use of `this` on the worker
  }

  UploadAssembly assembly_;
  v1::UploadRequest incoming_;
};

}  // namespace

CallShared::CallShared(PlannerBackend backend, ServiceOptions options)
    : backend_(std::move(backend)),
      options_(std::move(options)),
      limits_(options_.max_concurrent, PerClientLimit(options_)) {
  SP_CHECK(backend_.plan != nullptr && backend_.validate != nullptr);
  if (!options_.auth_tokens_file.empty()) {
    tokens_ = std::make_unique<TokenFile>(options_.auth_tokens_file, [this](const std::string& line) { Emit(line); });
  }
  pool_ =
      std::make_unique<WorkerPool>(options_.worker_threads > 0 ? options_.worker_threads : WorkerPool::DefaultSize());
}

absl::Status CallShared::Admit(const grpc::CallbackServerContext& context, RequestRecord* record) {
  const std::shared_ptr<const grpc::AuthContext> auth = context.auth_context();
  if (options_.require_tls && (auth == nullptr || !IsTlsConnection(*auth))) {
    return absl::UnauthenticatedError(
        "this port is plaintext and serves only health and reflection; call the server's TLS port");
  }
  if (tokens_ != nullptr) {
    std::vector<absl::string_view> authorization;
    const auto [first, last] = context.client_metadata().equal_range(kAuthorizationKey);
    for (auto it = first; it != last; ++it) authorization.emplace_back(it->second.data(), it->second.size());
    absl::StatusOr<std::string> name = tokens_->Authorize(authorization, record->method);
    if (!name.ok()) return name.status();
    record->client = absl::StrCat("token:", *name);
  } else if (auth != nullptr) {
    if (const std::string subject = ClientCertificateSubject(*auth); !subject.empty()) {
      record->client = absl::StrCat("cert:", subject);
    }
  }
  return limits_.TryAdmit(record->client);
}

void CallShared::Release(const RequestRecord& record) { limits_.Release(record.client); }

void CallShared::Log(const RequestRecord& r, const absl::Status& status) const {
  const double ms = std::chrono::duration<double, std::milli>(SteadyClock::now() - r.start).count();
  // client= names the token or certificate (never the token itself); "-" for an anonymous call.
  std::string line =
      absl::StrFormat("%s peer=%s bytes=%d faces=%d status=%s ms=%.1f client=%s", r.method, r.peer, r.request_bytes,
                      r.faces, absl::StatusCodeToString(status.code()), ms, r.client.empty() ? "-" : r.client);
  if (!status.ok() && r.stop_to_free_ms >= 0)
    absl::StrAppend(&line, absl::StrFormat(" stop_to_free_ms=%.1f", r.stop_to_free_ms));
  if (!status.ok()) absl::StrAppend(&line, " message=\"", status.message(), "\"");
  Emit(line);
}

void CallShared::Emit(const std::string& line) const {
  if (options_.log) {
    options_.log(line);
  } else {
    // One fprintf per line: stderr is unbuffered, so concurrent lines do not interleave.
    std::fprintf(stderr, "setup-planner-server: %s\n", line.c_str());
  }
}

grpc::ServerUnaryReactor* NewUnaryReactor(CallShared* shared, grpc::CallbackServerContext* context, const char* method,
                                          UnaryWork work) {
  return new UnaryReactor(shared, context, method, std::move(work));
}

grpc::ServerWriteReactor<v1::PlanEvent>* NewStreamPlanReactor(CallShared* shared, grpc::CallbackServerContext* context,
                                                              const v1::PlanRequest* request) {
  return new StreamPlanReactor(shared, context, request);
}

grpc::ServerBidiReactor<v1::UploadRequest, v1::PlanEvent>* NewUploadPlanReactor(CallShared* shared,
                                                                                grpc::CallbackServerContext* context) {
  return new UploadPlanReactor(shared, context);
}

}  // namespace sp::server
