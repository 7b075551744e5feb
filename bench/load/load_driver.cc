// sp_load: drives a setup-planner-server over loopback with N concurrent clients for a bounded
// time and reports throughput, p50/p99 latency, errors and the server's peak RSS (docs/
// PERFORMANCE.md, "Load"). It starts the server itself (--server BINARY, on 127.0.0.1:0) so it can
// read /proc/<pid>/status; RESOURCE_EXHAUSTED (over the concurrency limit) is counted apart and is
// not an error. Exits 1 when any call failed otherwise, so CI can run it as a smoke test.
//
//   sp_load --server build/server/setup-planner-server [--clients 16] [--max-concurrent 8]
//           [--seconds 10] [--part pocket_box] [--resolution 2] [--workers 2]
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <mutex>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "core/mesh/part_generators.h"
#include "grpcpp/grpcpp.h"
#include "setupplanner/v1/setup_planner.grpc.pb.h"

namespace {

namespace v1 = ::setupplanner::v1;
using Clock = std::chrono::steady_clock;

std::string Flag(int argc, char** argv, const std::string& name, const std::string& fallback) {
  for (int i = 1; i + 1 < argc; ++i) {
    if (argv[i] == "--" + name) return argv[i + 1];
  }
  return fallback;
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// VmRSS and VmHWM of `pid` in KiB (0 when unreadable).
void Rss(pid_t pid, long* rss_kib, long* hwm_kib) {
  const std::string status = ReadFile("/proc/" + std::to_string(pid) + "/status");
  std::smatch m;
  *rss_kib = std::regex_search(status, m, std::regex("VmRSS:\\s+(\\d+)")) ? std::stol(m[1]) : 0;
  *hwm_kib = std::regex_search(status, m, std::regex("VmHWM:\\s+(\\d+)")) ? std::stol(m[1]) : 0;
}

double Percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const size_t k = std::min(v.size() - 1, static_cast<size_t>(p * static_cast<double>(v.size())));
  return v[k];
}

}  // namespace

int main(int argc, char** argv) {
  const std::string server = Flag(argc, argv, "server", "");
  const int clients = std::atoi(Flag(argc, argv, "clients", "16").c_str());
  const int max_concurrent = std::atoi(Flag(argc, argv, "max-concurrent", "8").c_str());
  const double seconds = std::atof(Flag(argc, argv, "seconds", "10").c_str());
  const std::string part = Flag(argc, argv, "part", "pocket_box");
  const int resolution = std::atoi(Flag(argc, argv, "resolution", "2").c_str());
  const std::string workers = Flag(argc, argv, "workers", "2");
  if (server.empty() || clients < 1 || max_concurrent < 1 || !(seconds > 0) || seconds > 3600) {
    std::fprintf(stderr,
                 "usage: sp_load --server BINARY [--clients N] [--max-concurrent N] "
                 "[--seconds S (<= 3600)] [--part NAME] [--resolution R] [--workers W]\n");
    return 2;
  }
  sp::PartOptions part_options;
  part_options.resolution = resolution;
  absl::StatusOr<sp::TriangleMesh> mesh = sp::MakePart(part, part_options);
  if (!mesh.ok()) {
    std::fprintf(stderr, "sp_load: %s\n", std::string(mesh.status().message()).c_str());
    return 2;
  }
  v1::PlanRequest request;
  for (const sp::Vec3& v : mesh->vertices) {
    for (int c = 0; c < 3; ++c) request.mutable_mesh()->mutable_arrays()->add_coordinates(v[c]);
  }
  for (const sp::Face& f : mesh->faces) {
    for (int c = 0; c < 3; ++c) request.mutable_mesh()->mutable_arrays()->add_indices(f[c]);
  }
  request.mutable_tool()->set_radius(0.5);

  const std::string log_path = "/tmp/sp_load_server_" + std::to_string(::getpid()) + ".log";
  const std::string limit = "--max_concurrent=" + std::to_string(max_concurrent);
  const std::string worker_flag = "--workers=" + workers;
  const pid_t pid = ::fork();
  if (pid < 0) return 1;
  if (pid == 0) {
    if (std::freopen(log_path.c_str(), "w", stderr) == nullptr) std::_Exit(127);
    ::execl(server.c_str(), server.c_str(), "--listen=127.0.0.1:0", limit.c_str(), worker_flag.c_str(),
            static_cast<char*>(nullptr));
    std::_Exit(127);
  }
  int port = 0;
  for (int i = 0; i < 3000 && port == 0; ++i) {
    std::smatch m;
    const std::string log = ReadFile(log_path);
    if (std::regex_search(log, m, std::regex("listening on port (\\d+)"))) port = std::stoi(m[1]);
    if (port == 0) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  if (port == 0) {
    std::fprintf(stderr, "sp_load: the server did not start:\n%s", ReadFile(log_path).c_str());
    ::kill(pid, SIGKILL);
    ::waitpid(pid, nullptr, 0);
    return 1;
  }
  const std::string address = "127.0.0.1:" + std::to_string(port);

  std::mutex mutex;
  std::vector<double> latencies_ms;  // OK calls only
  std::map<std::string, int64_t> errors;
  std::atomic<int64_t> ok{0}, exhausted{0};
  const auto start = Clock::now();
  const auto end = start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
  std::vector<std::thread> threads;
  for (int c = 0; c < clients; ++c) {
    threads.emplace_back([&] {
      // One channel per client: N independent connections, as N client processes would have.
      grpc::ChannelArguments args;
      args.SetInt(GRPC_ARG_USE_LOCAL_SUBCHANNEL_POOL, 1);
      auto stub =
          v1::SetupPlanner::NewStub(grpc::CreateCustomChannel(address, grpc::InsecureChannelCredentials(), args));
      while (Clock::now() < end) {
        grpc::ClientContext context;
        context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(120));
        v1::PlanResponse response;
        const auto t0 = Clock::now();
        const grpc::Status status = stub->Plan(&context, request, &response);
        const double ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
        if (status.ok() && response.plan().setups_size() == 2) {
          ok.fetch_add(1);
          std::lock_guard<std::mutex> lock(mutex);
          latencies_ms.push_back(ms);
        } else if (status.error_code() == grpc::StatusCode::RESOURCE_EXHAUSTED) {
          exhausted.fetch_add(1);
          // A polite client backs off before retrying.
          std::this_thread::sleep_for(std::chrono::milliseconds(20));
        } else {
          std::lock_guard<std::mutex> lock(mutex);
          ++errors[std::to_string(status.error_code()) + " " + status.error_message()];
        }
      }
    });
  }
  // Sample the server's RSS each second: the first and last thirds show whether it is flat.
  std::vector<long> rss_samples;
  while (Clock::now() < end) {
    std::this_thread::sleep_for(std::chrono::seconds(1));
    long rss = 0, hwm = 0;
    Rss(pid, &rss, &hwm);
    rss_samples.push_back(rss);
  }
  for (std::thread& t : threads) t.join();
  const double elapsed = std::chrono::duration<double>(Clock::now() - start).count();
  long rss = 0, hwm = 0;
  Rss(pid, &rss, &hwm);
  ::kill(pid, SIGTERM);
  int wstatus = 0;
  ::waitpid(pid, &wstatus, 0);
  const bool clean_exit = WIFEXITED(wstatus) && WEXITSTATUS(wstatus) == 0;

  int64_t error_count = 0;
  for (const auto& [what, n] : errors) error_count += n;
  const size_t third = rss_samples.size() / 3;
  auto mean = [](const std::vector<long>& v, size_t a, size_t b) {
    double s = 0;
    for (size_t i = a; i < b; ++i) s += static_cast<double>(v[i]);
    return b > a ? s / static_cast<double>(b - a) / 1024.0 : 0.0;
  };
  std::printf("part %s r%d (%zu faces), %d clients, max_concurrent %d, workers %s, %.1f s\n", part.c_str(), resolution,
              mesh->faces.size(), clients, max_concurrent, workers.c_str(), elapsed);
  std::printf("ok %lld (%.2f plans/s), resource_exhausted %lld, errors %lld\n", static_cast<long long>(ok.load()),
              static_cast<double>(ok.load()) / elapsed, static_cast<long long>(exhausted.load()),
              static_cast<long long>(error_count));
  std::printf("latency of ok calls: p50 %.1f ms, p99 %.1f ms\n", Percentile(latencies_ms, 0.5),
              Percentile(latencies_ms, 0.99));
  std::printf("server RSS: peak %.1f MiB, mean first third %.1f MiB, mean last third %.1f MiB\n",
              static_cast<double>(hwm) / 1024.0, mean(rss_samples, 0, third),
              mean(rss_samples, rss_samples.size() - third, rss_samples.size()));
  std::printf("server exit after SIGTERM: %s\n", clean_exit ? "status 0" : "NOT CLEAN");
  for (const auto& [what, n] : errors) std::printf("  error x%lld: %s\n", static_cast<long long>(n), what.c_str());
  std::remove(log_path.c_str());
  return error_count == 0 && ok.load() > 0 && clean_exit ? 0 : 1;
}
