#include "core/cad/step_subprocess.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/mman.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <string>
#include <system_error>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "core/cad/tessellation_wire.h"
#include "core/common/field_error.h"
#include "core/common/status_macros.h"

extern char** environ;

namespace sp {
namespace {

absl::Status Error(const std::string& source, const std::string& what) {
  return absl::InvalidArgumentError(absl::StrCat(source, ": ", what));
}

bool WriteAll(int fd, absl::string_view bytes) {
  while (!bytes.empty()) {
    const ssize_t n = ::write(fd, bytes.data(), bytes.size());
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    bytes.remove_prefix(static_cast<size_t>(n));
  }
  return true;
}

// Closes a descriptor on scope exit.
struct Fd {
  int fd = -1;
  ~Fd() {
    if (fd >= 0) ::close(fd);
  }
};

// `executable`, or the first of StepWorkerCandidates() that exists when it is "".
absl::StatusOr<std::string> FindStepWorker(const std::string& executable, const std::string& source_name) {
  const std::vector<std::string> candidates =
      executable.empty() ? StepWorkerCandidates() : std::vector<std::string>{executable};
  for (const std::string& path : candidates) {
    if (::access(path.c_str(), X_OK) == 0) return path;
  }
  return absl::FailedPreconditionError(absl::StrCat(source_name, ": reading STEP needs the program ", kStepWorkerName,
                                                    " (installed beside setup-planner and setup-planner-server); "
                                                    "no executable at ",
                                                    absl::StrJoin(candidates, ", ")));
}

}  // namespace

std::vector<std::string> StepWorkerCandidates() {
  std::vector<std::string> candidates;
  std::error_code error;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", error);
  if (!error) candidates.push_back((self.parent_path() / kStepWorkerName).string());
  candidates.push_back(SP_STEP_WORKER_BUILD_PATH);
  return candidates;
}

absl::StatusOr<CadTessellation> ReadStepInChild(absl::string_view bytes, const std::string& source_name,
                                                const StepOptions& options, const StepWorkerLimits& limits,
                                                const StopToken& stop) {
  if (absl::Status s = ValidateStepOptions(options); !s.ok()) return s;
  if (bytes.empty()) return Error(source_name, "the file is empty");
  SP_ASSIGN_OR_RETURN(const std::string executable, FindStepWorker(limits.executable, source_name));
  Fd request;
  request.fd = ::memfd_create("sp-step-request", MFD_CLOEXEC);
  if (request.fd < 0) return absl::InternalError(absl::StrCat("step worker: memfd_create: ", std::strerror(errno)));
  if (!WriteAll(request.fd, EncodeStepRequest({source_name, options, std::string(bytes)})) ||
      ::lseek(request.fd, 0, SEEK_SET) != 0) {
    return absl::InternalError("step worker: cannot write the request");
  }
  int pipe_fds[2];
  if (::pipe2(pipe_fds, O_CLOEXEC) != 0) return absl::InternalError("step worker: pipe2 failed");
  Fd reply_read, reply_write;
  reply_read.fd = pipe_fds[0];
  reply_write.fd = pipe_fds[1];

  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, request.fd, STDIN_FILENO);
  posix_spawn_file_actions_adddup2(&actions, reply_write.fd, STDOUT_FILENO);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, "/dev/null", O_WRONLY, 0);
  const std::string seconds = absl::StrCat(limits.seconds);
  const std::string memory = absl::StrCat(limits.memory_mb);
  std::vector<char*> argv = {const_cast<char*>(executable.c_str()), const_cast<char*>(seconds.c_str()),
                             const_cast<char*>(memory.c_str()), nullptr};
  pid_t pid = -1;
  const int spawned = ::posix_spawn(&pid, executable.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (spawned != 0) {
    return absl::InternalError(absl::StrCat("step worker: cannot start ", executable, ": ", std::strerror(spawned)));
  }
  ::close(reply_write.fd);
  reply_write.fd = -1;

  const auto start = std::chrono::steady_clock::now();
  std::string reply;
  absl::Status stopped;
  bool timed_out = false;
  char buffer[1 << 16];
  for (;;) {
    pollfd p{reply_read.fd, POLLIN, 0};
    const int ready = ::poll(&p, 1, 50);
    if (ready > 0) {
      const ssize_t n = ::read(reply_read.fd, buffer, sizeof(buffer));
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) break;
      reply.append(buffer, static_cast<size_t>(n));
      continue;
    }
    if (ready < 0 && errno != EINTR) break;
    stopped = stop.Check();
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    timed_out = limits.seconds > 0 && elapsed > limits.seconds;
    if (!stopped.ok() || timed_out) {
      ::kill(pid, SIGKILL);
      break;
    }
  }
  int wait_status = 0;
  while (::waitpid(pid, &wait_status, 0) < 0 && errno == EINTR) {
  }
  if (!stopped.ok()) return stopped;
  // "<file>: reading the STEP file <what> the limit (S s, step_worker.seconds)".
  auto over_time_limit = [&](const char* what) {
    return PrefixMessage(FieldMessage()
                             .Text(absl::StrCat("reading the STEP file ", what, " the limit (", limits.seconds, " s, "))
                             .Field("step_worker.seconds")
                             .Text(")")
                             .Status(),
                         absl::StrCat(source_name, ": "));
  };
  if (timed_out) return over_time_limit("took longer than");
  if (WIFSIGNALED(wait_status)) {
    const int sig = WTERMSIG(wait_status);
    if (sig == SIGXCPU) return over_time_limit("used more CPU time than");
    return Error(
        source_name,
        absl::StrCat("OpenCASCADE crashed reading the STEP file (signal ", sig, ", ", strsignal(sig),
                     limits.memory_mb > 0 ? absl::StrCat("; memory limit ", limits.memory_mb, " MB") : "", ")"));
  }
  if (!WIFEXITED(wait_status) || WEXITSTATUS(wait_status) != 0) {
    return Error(source_name, absl::StrCat("the STEP worker failed (exit status ", WEXITSTATUS(wait_status), ")"));
  }
  absl::StatusOr<CadTessellation> decoded = DecodeStepReply(reply, source_name);
  if (!decoded.ok() && decoded.status().code() == absl::StatusCode::kResourceExhausted) {
    return Error(source_name, absl::StrCat(decoded.status().message(), " (memory limit ", limits.memory_mb,
                                           " MB, --step-memory-mb)"));
  }
  return decoded;
}

}  // namespace sp
