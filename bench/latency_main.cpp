// `swarm bench latency`: round trip of a small sample, ping and pong in separate processes
// on loopback, pong answering from its data callback. Pairs: plain UDP (the floor), each
// vendor's own API with its generated types (the baseline), our layer on each vendor, and
// our layer across vendors. Prints median, p99 and mean in microseconds. A benchmark, not a
// test: it reports figures and the targets, and exits 0 whenever it could measure.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <filesystem>
#include <mutex>
#include <thread>

#include <dds/dds.h>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fmt/format.h>

#include "Command.h"                // idlc (Cyclone) generated
#include "fastdds/CommandPubSubTypes.h"     // fastddsgen generated
#include "cyclone/cyclone_config.hpp"
#include "fastdds/fastdds_config.hpp"
#include "swarm/cli/cli.hpp"
#include "swarm/core/data.hpp"
#include "swarm/core/error.hpp"
#include "swarm/msg/command.hpp"
#include "perception_bench.hpp"
#include "replay_compare.hpp"
#include "process.hpp"
#include "sim_bench.hpp"
#include "frames.hpp"
#include "throughput.hpp"

extern char** environ;

namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;
namespace fdds = eprosima::fastdds::dds;
namespace sd = swarm::dds;

constexpr const char* kPingTopic = "bench/ping";
constexpr const char* kPongTopic = "bench/pong";

sd::Qos bench_qos() { return sd::qos::command(); }  // reliable, keep all: as fire commands

// The network profile of the pairs being measured ("loopback" or "shm"); a pong gets it as
// --network.
std::string g_network = "loopback";

// One reply slot: the ping side's data callback fills it, the ping loop waits on it. Replies
// carry the ping's number, so a late answer to an earlier ping never ends a later wait.
struct Reply {
  std::mutex m;
  std::condition_variable cv;
  std::int64_t last = -1;
  void arrived(std::uint32_t tick) {
    std::lock_guard lock(m);
    last = tick;
    cv.notify_one();
  }
  bool wait_for(std::uint32_t tick, std::chrono::milliseconds timeout) {
    std::unique_lock lock(m);
    return cv.wait_for(lock, timeout, [&] { return last == tick; });
  }
};

// ---------- the pingers and ponger for each kind ----------

// A pinger sends sample `i` and returns once the answer is back (false on timeout).
struct Pinger {
  virtual ~Pinger() = default;
  virtual bool ready(std::chrono::milliseconds timeout) = 0;
  virtual bool ping(std::uint32_t i) = 0;
};

class LayerPinger final : public Pinger {
 public:
  LayerPinger(sd::Backend b, int domain) : p_(sd::Participant::create(options(b, domain, "bench-ping"))) {
    sd::EndpointOptions eo;
    eo.qos = bench_qos();
    w_ = p_.writer<swarm::msg::FireCommand>(kPingTopic, eo);
    r_ = p_.reader<swarm::msg::FireCommand>(kPongTopic, eo, [this](const swarm::msg::FireCommand& c, const sd::SampleInfo&) { reply_.arrived(c.tick); });
  }
  static sd::ParticipantOptions options(sd::Backend b, int domain, const char* name) {
    return swarm::bench::participant_options(b, domain, name, g_network);
  }
  bool ready(std::chrono::milliseconds t) override { return w_.wait_matched(1, t) && r_.wait_matched(1, t); }
  bool ping(std::uint32_t i) override {
    swarm::msg::FireCommand c;
    c.tick = i;
    w_.write(c);
    return reply_.wait_for(i, 1s);
  }

 private:
  sd::Participant p_;
  sd::Writer<swarm::msg::FireCommand> w_;
  sd::Reader<swarm::msg::FireCommand> r_;
  Reply reply_;
};

void layer_pong(sd::Backend b, int domain) {
  auto p = sd::Participant::create(LayerPinger::options(b, domain, "bench-pong"));
  sd::EndpointOptions eo;
  eo.qos = bench_qos();
  auto w = p.writer<swarm::msg::FireCommand>(kPongTopic, eo);
  auto r = p.reader<swarm::msg::FireCommand>(kPingTopic, eo,
                                             [&w](const swarm::msg::FireCommand& c, const sd::SampleInfo&) { w.write(c); });
  while (!swarm::cli::g_stop) std::this_thread::sleep_for(20ms);
}

// Fast DDS through its own API and fastddsgen's types, under the backend's configuration.
class FastRaw : public fdds::DataReaderListener {
 public:
  FastRaw(int domain, const char* out_topic, const char* in_topic, std::function<void(swarm_idl::FireCommand&)> on) : on_(std::move(on)) {
    std::string address;
    auto o = LayerPinger::options(sd::Backend::fastdds, domain, "bench-fast-raw");
    pp_ = fdds::DomainParticipantFactory::get_instance()->create_participant(
        domain, swarm::dds::backend::fastdds_config::participant_qos(o, address));
    if (!pp_) throw swarm::Error("Fast DDS: no participant");
    fdds::TypeSupport ts(new swarm_idl::FireCommandPubSubType());
    ts.register_type(pp_);
    auto* tout = pp_->create_topic(out_topic, ts.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
    auto* tin = pp_->create_topic(in_topic, ts.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
    auto max = swarm::msg::type_support<swarm::msg::FireCommand>().max_cdr_bytes;
    auto wq = swarm::dds::backend::fastdds_config::writer_qos(bench_qos(), max);
    auto rq = swarm::dds::backend::fastdds_config::reader_qos(bench_qos(), max);
    // fastddsgen marks fixed-size types "plain", which turns on Fast DDS data sharing
    // (shared memory) where the layer's byte type goes through UDP. Compare like with like.
    wq.data_sharing().off();
    rq.data_sharing().off();
    writer_ = pp_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT)->create_datawriter(tout, wq);
    reader_ = pp_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT)->create_datareader(tin, rq, this);
  }
  ~FastRaw() override {
    reader_->set_listener(nullptr);
    pp_->delete_contained_entities();
    fdds::DomainParticipantFactory::get_instance()->delete_participant(pp_);
  }
  void on_data_available(fdds::DataReader* r) override {
    swarm_idl::FireCommand c;
    fdds::SampleInfo info;
    while (r->take_next_sample(&c, &info) == ReturnCode_t::RETCODE_OK)
      if (info.valid_data) on_(c);
  }
  void write(swarm_idl::FireCommand& c) { writer_->write(&c); }
  bool matched() {
    fdds::PublicationMatchedStatus a;
    fdds::SubscriptionMatchedStatus b;
    writer_->get_publication_matched_status(a);
    reader_->get_subscription_matched_status(b);
    return a.current_count > 0 && b.current_count > 0;
  }

 private:
  std::function<void(swarm_idl::FireCommand&)> on_;
  fdds::DomainParticipant* pp_ = nullptr;
  fdds::DataWriter* writer_ = nullptr;
  fdds::DataReader* reader_ = nullptr;
};

bool poll_until(const std::function<bool()>& f, std::chrono::milliseconds t) {
  auto end = Clock::now() + t;
  while (Clock::now() < end) {
    if (f()) return true;
    std::this_thread::sleep_for(5ms);
  }
  return f();
}

// Cyclone DDS through its C API and idlc's types, under the backend's configuration.
class CycloneRaw {
 public:
  CycloneRaw(int domain, const char* out_topic, const char* in_topic, std::function<void(swarm_idl_FireCommand&)> on)
      : on_(std::move(on)) {
    auto o = LayerPinger::options(sd::Backend::cyclonedds, domain, "bench-cyclone-raw");
    domain_ = dds_create_domain(static_cast<dds_domainid_t>(domain),
                                swarm::dds::backend::cyclone_config::domain_config(o).c_str());
    pp_ = dds_create_participant(static_cast<dds_domainid_t>(domain), nullptr, nullptr);
    if (domain_ < 0 || pp_ < 0) throw swarm::Error("Cyclone: no participant");
    dds_qos_t* q = dds_create_qos();
    swarm::dds::backend::cyclone_config::set_qos(q, bench_qos());
    auto tout = dds_create_topic(pp_, &swarm_idl_FireCommand_desc, out_topic, nullptr, nullptr);
    auto tin = dds_create_topic(pp_, &swarm_idl_FireCommand_desc, in_topic, nullptr, nullptr);
    writer_ = dds_create_writer(pp_, tout, q, nullptr);
    dds_listener_t* l = dds_create_listener(this);
    dds_lset_data_available(l, [](dds_entity_t rd, void* arg) {
      auto* self = static_cast<CycloneRaw*>(arg);
      swarm_idl_FireCommand c;
      void* samples[1] = {&c};
      dds_sample_info_t info;
      while (dds_take(rd, samples, &info, 1, 1) > 0)
        if (info.valid_data) self->on_(c);
    });
    reader_ = dds_create_reader(pp_, tin, q, l);
    dds_delete_listener(l);
    dds_delete_qos(q);
  }
  ~CycloneRaw() { dds_delete(domain_); }
  void write(const swarm_idl_FireCommand& c) {
    dds_write(writer_, &c);
    dds_write_flush(writer_);  // the domain batches writes, as the layer's (cyclone_backend.cpp)
  }
  bool matched() {
    dds_publication_matched_status_t a{};
    dds_subscription_matched_status_t b{};
    dds_get_publication_matched_status(writer_, &a);
    dds_get_subscription_matched_status(reader_, &b);
    return a.current_count > 0 && b.current_count > 0;
  }

 private:
  std::function<void(swarm_idl_FireCommand&)> on_;
  dds_entity_t domain_ = 0, pp_ = 0, writer_ = 0, reader_ = 0;
};

// The ping and pong sides over a vendor's own API, the same for both vendors.
std::uint32_t tick_of(const swarm_idl::FireCommand& c) { return c.tick(); }
std::uint32_t tick_of(const swarm_idl_FireCommand& c) { return c.tick; }
void set_tick(swarm_idl::FireCommand& c, std::uint32_t t) { c.tick(t); }
void set_tick(swarm_idl_FireCommand& c, std::uint32_t t) { c.tick = t; }

template <class Dds, class Sample>
class RawPinger final : public Pinger {
 public:
  explicit RawPinger(int domain) : dds_(domain, kPingTopic, kPongTopic, [this](Sample& c) { reply_.arrived(tick_of(c)); }) {}
  bool ready(std::chrono::milliseconds t) override { return poll_until([&] { return dds_.matched(); }, t); }
  bool ping(std::uint32_t i) override {
    Sample c{};
    set_tick(c, i);
    dds_.write(c);
    return reply_.wait_for(i, 1s);
  }

 private:
  Reply reply_;
  Dds dds_;
};

template <class Dds, class Sample>
void raw_pong(int domain) {
  Dds* self = nullptr;
  Dds dds(domain, kPongTopic, kPingTopic, [&self](Sample& c) { self->write(c); });
  self = &dds;
  while (!swarm::cli::g_stop) std::this_thread::sleep_for(20ms);
}

using FastRawPinger = RawPinger<FastRaw, swarm_idl::FireCommand>;
using CycloneRawPinger = RawPinger<CycloneRaw, swarm_idl_FireCommand>;

// Plain UDP on loopback: the floor. The pong learns the ping's port from its first datagram.
class UdpPinger final : public Pinger {
 public:
  UdpPinger() {
    fd_ = socket(AF_INET, SOCK_DGRAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    bind(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a);
    socklen_t n = sizeof a;
    getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &n);
    port_ = ntohs(a.sin_port);
    timeval tv{1, 0};
    setsockopt(fd_, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  }
  ~UdpPinger() override { close(fd_); }
  int port() const { return port_; }
  bool ready(std::chrono::milliseconds) override {
    char buf[16];
    socklen_t n = sizeof peer_;
    return recvfrom(fd_, buf, sizeof buf, 0, reinterpret_cast<sockaddr*>(&peer_), &n) > 0;  // the pong's hello
  }
  bool ping(std::uint32_t i) override {
    char buf[16]{};
    std::memcpy(buf, &i, sizeof i);
    sendto(fd_, buf, sizeof buf, 0, reinterpret_cast<sockaddr*>(&peer_), sizeof peer_);
    for (;;) {
      if (recv(fd_, buf, sizeof buf, 0) != sizeof buf) return false;
      std::uint32_t got = 0;
      std::memcpy(&got, buf, sizeof got);
      if (got == i) return true;
    }
  }

 private:
  int fd_ = -1;
  int port_ = 0;
  sockaddr_in peer_{};
};

void udp_pong(int ping_port) {
  int fd = socket(AF_INET, SOCK_DGRAM, 0);
  sockaddr_in to{};
  to.sin_family = AF_INET;
  to.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  to.sin_port = htons(static_cast<std::uint16_t>(ping_port));
  timeval tv{0, 100'000};
  setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  char buf[16]{};
  sendto(fd, buf, sizeof buf, 0, reinterpret_cast<sockaddr*>(&to), sizeof to);
  while (!swarm::cli::g_stop) {
    auto n = recv(fd, buf, sizeof buf, 0);
    if (n > 0) sendto(fd, buf, static_cast<std::size_t>(n), 0, reinterpret_cast<sockaddr*>(&to), sizeof to);
  }
  close(fd);
}

// ---------- the driver ----------

struct Stats {
  double median = 0, p99 = 0, mean = 0;
  int lost = 0;
};

Stats measure(Pinger& p, int samples, int warmup) {
  Stats s;
  std::vector<double> us;
  us.reserve(static_cast<std::size_t>(samples));
  for (int i = 0; i < warmup + samples; ++i) {
    auto t0 = Clock::now();
    bool ok = p.ping(static_cast<std::uint32_t>(i));
    auto dt = std::chrono::duration<double, std::micro>(Clock::now() - t0).count();
    if (!ok) {
      if (std::getenv("SWARM_BENCH_DEBUG")) std::fprintf(stderr, "no answer to ping %d within 1 s\n", i);
      ++s.lost;
      continue;
    }
    if (i >= warmup) us.push_back(dt);
  }
  if (us.empty()) return s;
  std::sort(us.begin(), us.end());
  s.median = us[us.size() / 2];
  s.p99 = us[std::min(us.size() - 1, us.size() * 99 / 100)];
  double sum = 0;
  for (double v : us) sum += v;
  s.mean = sum / static_cast<double>(us.size());
  return s;
}

pid_t spawn_pong(const std::vector<std::string>& args) {
  std::vector<std::string> all{swarm::bench::self_exe(), "pong"};
  all.insert(all.end(), args.begin(), args.end());
  return swarm::bench::spawn(all);
}

void stop(pid_t pid) {
  kill(pid, SIGTERM);
  int status = 0;
  waitpid(pid, &status, 0);
}

// Runs each pair (a pinger here, its pong in a child process) and prints its row as it ends.
class LatencyTable {
 public:
  LatencyTable(int samples, int warmup) : samples_(samples), warmup_(warmup) {
    std::printf("swarm bench latency: round trip of a 16-byte sample (swarm_idl::FireCommand), reliable keep-all,\n"
                "per network profile (loopback UDP; shm: shared memory where the vendor can); ping and pong in\n"
                "separate processes, pong answers from its data callback;\n"
                "%d round trips per pair after %d warm-up. Figures in microseconds.\n\n",
                samples, warmup);
    std::printf("%-40s %10s %10s %10s %6s\n", "pair (ping -> pong)", "median", "p99", "mean", "lost");
  }

  void run_pair(const std::string& name, Pinger& p, const std::vector<std::string>& pong_args) {
    pid_t child = spawn_pong(pong_args);
    Stats s;
    // Matched on this side does not mean matched on the other: ping until one answer.
    auto primed = [&] {
      auto end = Clock::now() + 15s;
      for (std::uint32_t i = 0; Clock::now() < end; ++i)
        if (p.ping(i)) return true;
      return false;
    };
    if (p.ready(15s) && primed()) {
      s = measure(p, samples_, warmup_);
    } else {
      s.lost = -1;
    }
    stop(child);
    if (s.lost < 0) std::printf("%-40s %s\n", name.c_str(), "did not match within 15 s");
    else std::printf("%-40s %10.1f %10.1f %10.1f %6d\n", name.c_str(), s.median, s.p99, s.mean, s.lost);
    std::fflush(stdout);
    rows_.push_back({name, s});
  }

  // The layer's overhead over each vendor's own API, and Cyclone against the UDP floor.
  void print_targets() const {
    auto overhead = [&](const char* layer, const char* raw) {
      double l = median(layer), r = median(raw);
      return r > 0 ? 100.0 * (l - r) / r : 0.0;
    };
    double fast_over = overhead("fast -> fast (swarm layer)", "fast -> fast (Fast DDS API)");
    double cyc_over = overhead("cyclone -> cyclone (swarm layer)", "cyclone -> cyclone (Cyclone C API)");
    const double floor = median("udp (floor)");
    auto of_floor = [&](const char* row) { return floor > 0 ? median(row) / floor : 0.0; };
    std::printf("\nlayer overhead on the median: Fast DDS %+.1f%%, Cyclone DDS %+.1f%% (target: at most +10%%)\n",
                fast_over, cyc_over);
    std::printf("Cyclone through the layer: %.2fx the UDP floor (target: within 2x)\n",
                of_floor("cyclone -> cyclone (swarm layer)"));
    const double cyc = median("cyclone -> cyclone (swarm layer)");
    if (cyc > 0)
      std::printf("Fast DDS through the layer, loopback UDP: %.2fx Cyclone's (target: at most 1.5x)\n",
                  median("fast -> fast (swarm layer)") / cyc);
    if (median("fast -> fast (swarm layer) [shm]") > 0)
      std::printf("shm: Fast DDS %.2fx the UDP floor (target: at most 1x), Cyclone %.2fx (target: at most 0.5x; "
                  "Cyclone stays on UDP, see the README)\n",
                  of_floor("fast -> fast (swarm layer) [shm]"), of_floor("cyclone -> cyclone (swarm layer) [shm]"));
  }

 private:
  struct Row {
    std::string name;
    Stats stats;
  };
  double median(const std::string& n) const {
    for (auto& r : rows_)
      if (r.name == n) return r.stats.median;
    return 0.0;
  }

  int samples_, warmup_;
  std::vector<Row> rows_;
};

// " [shm]" after a row of the shm profile.
std::string suffix() { return g_network == "loopback" ? "" : " [" + g_network + "]"; }

// Every pair in turn for each profile, one DDS domain each from `domain` on.
int run_latency(int samples, int warmup, int domain, const std::vector<std::string>& profiles) {
  LatencyTable table(samples, warmup);
  int d = domain;
  auto layer_pair = [&](const std::string& name, sd::Backend ping, const char* pong) {
    LayerPinger p(ping, d);
    table.run_pair(name + suffix(), p, {"layer", std::to_string(d), "--backend", pong, "--network", g_network});
  };
  {
    UdpPinger p;
    table.run_pair("udp (floor)", p, {"udp", std::to_string(p.port())});
  }
  for (const auto& profile : profiles) {
    g_network = profile;
    {
      FastRawPinger p(d);
      table.run_pair("fast -> fast (Fast DDS API)" + suffix(), p, {"fast-raw", std::to_string(d), "--network", g_network});
    }
    ++d;
    layer_pair("fast -> fast (swarm layer)", sd::Backend::fastdds, "fast");
    ++d;
    if (profile == "loopback") {  // (Cyclone's own API has no shared memory here either)
      CycloneRawPinger p(d);
      table.run_pair("cyclone -> cyclone (Cyclone C API)", p, {"cyclone-raw", std::to_string(d)});
    }
    ++d;
    layer_pair("cyclone -> cyclone (swarm layer)", sd::Backend::cyclonedds, "cyclone");
    ++d;
    layer_pair("fast -> cyclone (swarm layer)", sd::Backend::fastdds, "cyclone");
    ++d;
    layer_pair("cyclone -> fast (swarm layer)", sd::Backend::cyclonedds, "fast");
    ++d;
  }
  table.print_targets();
  return 0;
}

// The answering side of one pair, until SIGTERM.
int run_pong(const std::string& kind, int arg, const std::string& backend) {
  if (kind == "udp") udp_pong(arg);
  else if (kind == "layer") layer_pong(sd::parse_backend(backend), arg);
  else if (kind == "fast-raw") raw_pong<FastRaw, swarm_idl::FireCommand>(arg);
  else if (kind == "cyclone-raw") raw_pong<CycloneRaw, swarm_idl_FireCommand>(arg);
  return 0;
}

// The subcommands and their flags.
struct Commands {
  std::string log_level = "warn";
  CLI::App *latency = nullptr, *sim = nullptr, *perception = nullptr, *compare = nullptr, *pong = nullptr,
           *throughput = nullptr, *frames = nullptr;
  int frame_count = 90, frames_domain = 213;
  std::string frame_size;
  int throughput_samples = 20000, throughput_domain = 212, sink_expected = 0;
  std::vector<std::string> throughput_pairs{"fast:fast", "cyclone:cyclone", "fast:cyclone", "cyclone:fast"};
  std::string sink_result;
  int samples = 10000, warmup = 500, domain = 200;
  std::vector<std::string> profiles{"loopback", "shm"};
  std::string scenario_file = "scenarios/paper-3v3.yaml";
  int sim_steps = 20000, lockstep_ticks = 2000;
  std::string perception_config = "perception/sim-overhead.yaml";
  int perception_frames = 100, perception_domain = 210;
  std::string recorded, replayed;
  std::string kind, backend;
  int arg = 0;

  void add(CLI::App& app) {
    swarm::cli::add_log_flag(app, log_level);
    latency = app.add_subcommand("latency", "round trip of a 16-byte sample for each vendor pair, with UDP and vendor baselines");
    latency->add_option("--samples", samples, "round trips measured per pair")
        ->capture_default_str()
        ->check(swarm::cli::in_range(swarm::limits::kSamples));
    latency->add_option("--warmup", warmup, "round trips discarded first")
        ->capture_default_str()
        ->check(swarm::cli::in_range(swarm::Range<int>{0, swarm::limits::kSamples.hi}));
    latency->add_option("--domain", domain, "first DDS domain id used (one per pair, 6 per profile: 12 in all)")
        ->capture_default_str()
        ->check(swarm::cli::in_range(swarm::Range<int>{0, swarm::limits::kDomainId.hi - 12}));
    latency->add_option("--profiles", profiles, "network profiles measured, in turn: loopback, shm")
        ->delimiter(',')
        ->capture_default_str()
        ->check(CLI::IsMember({"loopback", "shm"}));
    throughput = app.add_subcommand("throughput", "reliable keep-all bursts of 16-byte and 1 KiB samples per vendor pair, beside Cyclone's ddsperf");
    throughput->add_option("--samples", throughput_samples, "samples per pair and size")
        ->capture_default_str()
        ->check(swarm::cli::in_range(swarm::limits::kSamples));
    throughput->add_option("--domain", throughput_domain, "first DDS domain id used (one per pair, 18 in all)")
        ->capture_default_str()
        ->check(swarm::cli::in_range(swarm::Range<int>{0, swarm::limits::kDomainId.hi - 18}));
    throughput->add_option("--pairs", throughput_pairs, "vendor pairs measured (SOURCE:SINK), in turn")
        ->delimiter(',')
        ->capture_default_str()
        ->check(CLI::IsMember({"fast:fast", "cyclone:cyclone", "fast:cyclone", "cyclone:fast"}));
    frames = app.add_subcommand("frames", "camera frames (640x480, 1280x720) at 30 Hz per vendor and network profile: "
                                          "publication-to-callback latency, frames lost");
    frames->add_option("--frames", frame_count, "frames per row (30 a second)")
        ->capture_default_str()
        ->check(swarm::cli::in_range(swarm::Range<int>{1, 100000}));
    frames->add_option("--domain", frames_domain, "first DDS domain id used (one per row, 8 in all)")
        ->capture_default_str()
        ->check(swarm::cli::in_range(swarm::Range<int>{0, swarm::limits::kDomainId.hi - 8}));
    sim = app.add_subcommand("sim", "simulation core steps/s (3v3, 10v10, 50v50) and lockstep ticks/s over DDS");
    sim->add_option("--scenario", scenario_file, "scenario file")->capture_default_str();
    sim->add_option("--steps", sim_steps, "in-process steps per team size")->capture_default_str();
    sim->add_option("--ticks", lockstep_ticks, "lockstep ticks per match")->capture_default_str();
    perception = app.add_subcommand("perception", "AprilTag detection + pose ms per frame (640x480, 1280x720; 1 and 2 threads) and end-to-end latency through swarm perception");
    perception->add_option("--config", perception_config, "perception config")->capture_default_str();
    perception->add_option("--frames", perception_frames, "frames per measurement")
        ->capture_default_str()
        ->check(swarm::cli::in_range(swarm::limits::kSamples));
    perception->add_option("--domain", perception_domain, "DDS domain of the latency measurement")
        ->capture_default_str()
        ->check(swarm::cli::in_range(swarm::limits::kDomainId));
    compare = app.add_subcommand("replay-compare",
                                 "a recording vs a recording of its replay: same sample stream? timing errors");
    compare->add_option("recorded", recorded, "the original recording")->required();
    compare->add_option("replayed", replayed, "a recording of `swarm replay` of it")->required();
    pong = app.add_subcommand("pong", "(internal) the answering side of one pair");
    pong->group("");
    pong->add_option("kind", kind)->required();
    pong->add_option("arg", arg)->required();
    pong->add_option("--backend", backend);
    pong->add_option("--network", g_network);
    pong->add_option("--size", frame_size);
    pong->add_option("--expected", sink_expected);
    pong->add_option("--result", sink_result);
    app.require_subcommand(1);
  }

  int run() const {
    swarm::cli::setup_logging(log_level);
    if (*sim) return swarm::bench::run_sim_bench(swarm::data::find(scenario_file), sim_steps, lockstep_ticks);
    if (*perception) return swarm::bench::run_perception_bench(swarm::data::find(perception_config), perception_frames, perception_domain);
    if (*compare) return swarm::bench::run_replay_compare(recorded, replayed);
    if (*throughput) return swarm::bench::run_throughput(throughput_samples, throughput_domain, throughput_pairs);
    if (*frames) return swarm::bench::run_frames(frame_count, frames_domain);
    if (*pong && kind == "frames") {
      int w = 0, h = 0;
      if (std::sscanf(frame_size.c_str(), "%dx%d", &w, &h) != 2 || w <= 0 || h <= 0)
        throw swarm::Error("--size: expected WIDTHxHEIGHT, got '" + frame_size + "'");
      return swarm::bench::run_frame_source(backend, g_network, arg, w, h, sink_expected);
    }
    if (*pong && kind == "sink") return swarm::bench::run_sink(backend, arg, std::stoi(frame_size), sink_expected, sink_result);
    if (*pong) return run_pong(kind, arg, backend);
    return run_latency(samples, warmup, domain, profiles);
  }
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Benchmarks of the DDS layer.", "swarm bench"};
  Commands c;
  c.add(app);
  return swarm::cli::run(app, argc, argv, [&] { return c.run(); });
}
