#include "core/cad/step_subprocess.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/mman.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "core/cad/tessellation_wire.h"
#include "core/common/field_error.h"

extern char** environ;

namespace sp {
namespace {

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
constexpr bool kSanitized = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
constexpr bool kSanitized = true;
#else
constexpr bool kSanitized = false;
#endif
#else
constexpr bool kSanitized = false;
#endif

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

std::string ReadAllFromFd(int fd) {
  std::string out;
  char buffer[1 << 16];
  for (;;) {
    const ssize_t n = ::read(fd, buffer, sizeof(buffer));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    out.append(buffer, static_cast<size_t>(n));
  }
  return out;
}

// Closes a descriptor on scope exit.
struct Fd {
  int fd = -1;
  ~Fd() {
    if (fd >= 0) ::close(fd);
  }
};

}  // namespace

int MaybeRunStepWorker(int argc, char** argv) {
  if (argc < 2 || std::strcmp(argv[1], kStepWorkerFlag) != 0) return -1;
  const double seconds = argc > 2 ? std::atof(argv[2]) : 120.0;
  const long long memory_mb = argc > 3 ? std::atoll(argv[3]) : 4096;
  rlimit none{0, 0};
  ::setrlimit(RLIMIT_CORE, &none);
  if (seconds > 0) {
    const rlim_t cpu = static_cast<rlim_t>(std::ceil(seconds)) + 1;
    rlimit limit{cpu, cpu + 1};
    ::setrlimit(RLIMIT_CPU, &limit);
  }
  // Sanitizers reserve terabytes of address space: an RLIMIT_AS would stop them at start-up.
  if (memory_mb > 0 && !kSanitized) {
    const rlim_t bytes = static_cast<rlim_t>(memory_mb) << 20;
    rlimit limit{bytes, bytes};
    ::setrlimit(RLIMIT_AS, &limit);
  }
  const std::string input = ReadAllFromFd(STDIN_FILENO);
  absl::StatusOr<StepRequest> request = DecodeStepRequest(input);
  absl::StatusOr<CadTessellation> reply =
      request.ok() ? ReadStep(request->bytes, request->source_name, request->options) : request.status();
  return WriteAll(STDOUT_FILENO, EncodeStepReply(reply)) ? 0 : 3;
}

absl::StatusOr<CadTessellation> ReadStepInChild(absl::string_view bytes, const std::string& source_name,
                                                const StepOptions& options, const StepWorkerLimits& limits,
                                                const StopToken& stop) {
  if (absl::Status s = ValidateStepOptions(options); !s.ok()) return s;
  if (bytes.empty()) return Error(source_name, "the file is empty");
  const std::string executable = limits.executable.empty() ? "/proc/self/exe" : limits.executable;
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
  std::vector<char*> argv = {const_cast<char*>(executable.c_str()), const_cast<char*>(kStepWorkerFlag),
                             const_cast<char*>(seconds.c_str()), const_cast<char*>(memory.c_str()), nullptr};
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
  if (timed_out) {
    return PrefixMessage(
        FieldMessage()
            .Text(absl::StrCat("reading the STEP file took longer than the limit (", limits.seconds, " s, "))
            .Field("step_worker.seconds")
            .Text(")")
            .Status(),
        absl::StrCat(source_name, ": "));
  }
  if (WIFSIGNALED(wait_status)) {
    const int sig = WTERMSIG(wait_status);
    if (sig == SIGXCPU) {
      return PrefixMessage(
          FieldMessage()
              .Text(absl::StrCat("reading the STEP file used more CPU time than the limit (", limits.seconds, " s, "))
              .Field("step_worker.seconds")
              .Text(")")
              .Status(),
          absl::StrCat(source_name, ": "));
    }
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
