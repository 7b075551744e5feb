// setup-planner-step-worker SECONDS MEMORY_MB: reads one STEP request on stdin, reads and
// tessellates the file with OpenCASCADE (core/cad/step_reader.h) and writes the reply on stdout,
// both in the byte format of core/cad/tessellation_wire.h. core/cad/step_subprocess.h starts it
// for every STEP file the CLI and the server read, so a file that crashes OpenCASCADE or loops in
// it costs this process only; it is the only program that links OpenCASCADE.
//
// It limits itself before reading: CPU time to SECONDS rounded up plus one (0 = none; the parent
// kills it at SECONDS of wall-clock time), address space to MEMORY_MB (0 = none), no core files.
#include <sys/resource.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>

#include "absl/strings/numbers.h"
#include "core/cad/step_reader.h"
#include "core/cad/tessellation_wire.h"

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

void LimitThisProcess(double seconds, int64_t memory_mb) {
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
}

std::string ReadStdin() {
  std::string input;
  char buffer[1 << 16];
  size_t n = 0;
  while ((n = std::fread(buffer, 1, sizeof(buffer), stdin)) > 0) input.append(buffer, n);
  return input;
}

}  // namespace

int main(int argc, char** argv) {
  double seconds = 0;
  int64_t memory_mb = 0;
  if (argc != 3 || !absl::SimpleAtod(argv[1], &seconds) || !absl::SimpleAtoi(argv[2], &memory_mb) || !(seconds >= 0) ||
      memory_mb < 0) {
    std::fprintf(stderr,
                 "usage: setup-planner-step-worker SECONDS MEMORY_MB < request > reply\n"
                 "(started by setup-planner and setup-planner-server to read a STEP file)\n");
    return 2;
  }
  LimitThisProcess(seconds, memory_mb);
  const absl::StatusOr<sp::StepRequest> request = sp::DecodeStepRequest(ReadStdin());
  const absl::StatusOr<sp::CadTessellation> reply =
      request.ok() ? sp::ReadStep(request->bytes, request->source_name, request->options) : request.status();
  const std::string bytes = sp::EncodeStepReply(reply);
  const bool written = std::fwrite(bytes.data(), 1, bytes.size(), stdout) == bytes.size() && std::fflush(stdout) == 0;
  return written ? 0 : 3;
}
