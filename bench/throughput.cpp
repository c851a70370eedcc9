#include "throughput.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <thread>

#include "cyclone/cyclone_config.hpp"
#include "process.hpp"
#include "swarm/cli/cli.hpp"
#include "swarm/core/clock.hpp"
#include "swarm/core/error.hpp"
#include "swarm/dds/participant.hpp"
#include "swarm/dds/qos.hpp"
#include "swarm/msg/camera.hpp"
#include "swarm/msg/command.hpp"

namespace swarm::bench {
namespace {

using namespace std::chrono_literals;
namespace sd = swarm::dds;
constexpr const char* kTopic = "bench/throughput";
constexpr int kLarge = 1024;
constexpr int kBurst = 1000;  // samples per write_all() in the burst rows

using swarm::bench::participant_options;

sd::EndpointOptions endpoint() {
  sd::EndpointOptions eo;
  eo.qos = sd::qos::command();  // reliable, keep all
  return eo;
}

// A 1 KiB sample: a camera frame whose encoded size is kLarge bytes.
msg::CameraFrame large_sample() {
  msg::CameraFrame f;
  std::vector<std::uint8_t> out;
  msg::type_support<msg::CameraFrame>().encode(&f, out);
  f.data.assign(kLarge - out.size(), 0x5a);
  return f;
}

template <class T>
std::size_t cdr_bytes(const T& m) {
  std::vector<std::uint8_t> out;
  msg::type_support<T>().encode(&m, out);
  return out.size();
}

struct Result {
  long received = -1;
  double seconds = 0;  // first to last receive
  double write_s = 0;  // the sender's writes
  long refused = 0;    // writes the vendor refused (history full past the blocking time)
};

// burst: samples per Writer::write_all() call (packed into few datagrams where the vendor
// can), or 0: one write() per sample.
template <class T>
Result one_pair(sd::Backend from, const std::string& to, int domain, const T& sample, int samples, int burst) {
  const auto file =
      (std::filesystem::temp_directory_path() / fmt::format("swarm-throughput-{}-{}", getpid(), domain)).string();
  std::error_code ec;
  pid_t sink = spawn({self_exe(), "pong", "sink", std::to_string(domain), "--backend", to, "--size",
                      std::to_string(cdr_bytes(sample)), "--expected", std::to_string(samples), "--result", file});
  Result r;
  {
    auto p = sd::Participant::create(participant_options(from, domain, "bench-source"));
    auto w = p.writer<T>(kTopic, endpoint());
    // Both sides matched: the writer sees the reader, the sink says its reader sees the writer
    // (a volatile reader that matches late never gets what was written before).
    auto ready = [&] {
      const auto end = std::chrono::steady_clock::now() + 15s;
      while (std::chrono::steady_clock::now() < end) {
        if (std::filesystem::exists(file + ".ready")) return true;
        std::this_thread::sleep_for(10ms);
      }
      return false;
    };
    if (w.wait_matched(1, 15s) && ready()) {
      const std::vector<T> batch(static_cast<std::size_t>(std::max(burst, 1)), sample);
      const auto t0 = std::chrono::steady_clock::now();
      if (burst > 0) {
        for (int i = 0; i < samples; i += burst) {
          const auto n = static_cast<std::size_t>(std::min(burst, samples - i));
          r.refused += static_cast<long>(n - w.write_all(std::span<const T>(batch.data(), n)));
        }
      } else {
        for (int i = 0; i < samples; ++i) r.refused += w.write(batch[0]) ? 0 : 1;
      }
      r.write_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      w.wait_acknowledged(30s);
    }
  }
  reap(sink, 40s);
  std::ifstream in(file);
  std::uint64_t first = 0, last = 0;
  if (in >> r.received >> first >> last) r.seconds = static_cast<double>(last - first) * 1e-9;
  std::filesystem::remove(file, ec);
  std::filesystem::remove(file + ".ready", ec);
  return r;
}

// ddsperf pub/sub on Cyclone with our loopback configuration; the sub's best second.
std::string ddsperf_row(int domain, int size) {
  const auto xml =
      sd::backend::cyclone_config::domain_config(participant_options(sd::Backend::cyclonedds, domain, "ddsperf"));
  setenv("CYCLONEDDS_URI", xml.c_str(), 1);
  const auto out = (std::filesystem::temp_directory_path() / fmt::format("swarm-ddsperf-{}", getpid())).string();
  pid_t sub = spawn({"ddsperf", "-i", std::to_string(domain), "-D", "5", "sub"}, out);
  std::this_thread::sleep_for(300ms);
  pid_t pub =
      spawn({"ddsperf", "-i", std::to_string(domain), "-D", "5", "pub", "size", std::to_string(size)}, out + ".pub");
  reap(pub, 15s);
  reap(sub, 15s);
  unsetenv("CYCLONEDDS_URI");
  std::ifstream in(out);
  std::string line;
  double best = 0;
  long lost = 0;
  const std::regex re(R"(size (\d+) total (\d+) lost (\d+) delta \d+ lost \d+ rate ([0-9.]+) kS/s)");
  while (std::getline(in, line)) {
    std::smatch m;
    if (std::regex_search(line, m, re)) {
      best = std::max(best, std::stod(m[4]));
      lost = std::stol(m[3]);
    }
  }
  std::error_code ec;
  std::filesystem::remove(out, ec);
  std::filesystem::remove(out + ".pub", ec);
  if (best == 0) return "did not run (is ddsperf installed? cyclonedds-tools)";
  return fmt::format("{:10.0f} samples/s {:8.1f} MB/s   (best second of 5; lost {})", best * 1e3,
                     best * 1e3 * size / 1e6, lost);
}

}  // namespace

int run_sink(const std::string& backend, int domain, int size, int expected, const std::string& result_file) {
  std::atomic<long> n{0};
  std::atomic<std::uint64_t> first{0}, last{0};
  auto p = sd::Participant::create(participant_options(sd::parse_backend(backend), domain, "bench-sink"));
  auto on = [&](auto&&...) {
    const auto t = system_now_ns();
    if (n++ == 0) first = t;
    last = t;
  };
  sd::RawReader r;
  if (size >= kLarge)
    r = p.reader<msg::CameraFrame>(kTopic, endpoint(), on);
  else
    r = p.reader<msg::FireCommand>(kTopic, endpoint(), on);
  if (r.wait_matched(1, 15s)) std::ofstream(result_file + ".ready") << "matched\n";
  const auto start = std::chrono::steady_clock::now();
  auto idle_since = start;
  long seen = 0;
  while (!swarm::cli::g_stop && n < expected && std::chrono::steady_clock::now() - start < 60s) {
    std::this_thread::sleep_for(10ms);
    if (n != seen) seen = n, idle_since = std::chrono::steady_clock::now();
    if (seen > 0 && std::chrono::steady_clock::now() - idle_since > 3s) break;
  }
  std::ofstream(result_file) << n.load() << " " << first.load() << " " << last.load() << "\n";
  return 0;
}

int run_throughput(int samples, int domain, const std::vector<std::string>& pairs) {
  std::printf(
      "swarm bench throughput: %d samples written back to back per pair, reliable keep-all (the\n"
      "command QoS), loopback UDP, the sink in another process; rate = received / (last - first\n"
      "receive); the write_all rows write bursts of %d samples (packed into few datagrams where\n"
      "the vendor can). Beside it, Cyclone's own ddsperf (pub as fast as possible, 5 s, its writes\n"
      "batched: many samples a datagram) under the same loopback configuration.\n\n",
      samples, kBurst);
  std::printf("%-36s %7s %11s %12s %9s %10s\n", "pair (source -> sink)", "bytes", "received", "samples/s", "MB/s",
              "write s");
  const msg::FireCommand small{};
  const auto large = large_sample();
  int d = domain;
  for (int size : {16, kLarge}) {
    for (int burst : {0, kBurst})
      for (auto [from, to] : {std::pair{sd::Backend::fastdds, "fast"}, std::pair{sd::Backend::cyclonedds, "cyclone"},
                              std::pair{sd::Backend::fastdds, "cyclone"}, std::pair{sd::Backend::cyclonedds, "fast"}}) {
        const char* source = from == sd::Backend::fastdds ? "fast" : "cyclone";
        const int pair_domain = d++;
        if (std::find(pairs.begin(), pairs.end(), fmt::format("{}:{}", source, to)) == pairs.end()) continue;
        const auto name = fmt::format("{} -> {}{}", source, to, burst ? fmt::format(" (write_all {})", burst) : "");
        Result r = size < kLarge ? one_pair(from, to, pair_domain, small, samples, burst)
                                 : one_pair(from, to, pair_domain, large, samples, burst);
        const std::size_t bytes = size < kLarge ? cdr_bytes(small) : cdr_bytes(large);
        if (r.received < 0) {
          std::printf("%-36s %7zu %s\n", name.c_str(), bytes, "no result (did not match?)");
        } else {
          const double rate = r.seconds > 0 ? static_cast<double>(r.received) / r.seconds : 0;
          const long lost = samples - r.refused - r.received;
          std::string note;
          if (r.refused) note += fmt::format("  {} writes refused (history full)", r.refused);
          if (lost) note += fmt::format("  {} written but lost", lost);
          std::printf("%-36s %7zu %5ld/%-5d %12.0f %9.1f %10.2f%s\n", name.c_str(), bytes, r.received, samples, rate,
                      rate * static_cast<double>(bytes) / 1e6, r.write_s, note.c_str());
        }
        std::fflush(stdout);
      }
    std::printf("%-36s %7d %s\n", "ddsperf (Cyclone's own)", size, ddsperf_row(d++, size).c_str());
    std::fflush(stdout);
  }
  return 0;
}

}  // namespace swarm::bench
