// A participant that tries to write one topic in one partition, for security_test.sh: it
// creates a writer (DDS Security may refuse it here, on this participant's permissions),
// then writes a default sample of the topic's type every 100 ms for --duration seconds.
// Prints what happened; exit 0 wrote, 3 the writer was refused, 2 bad input.
#include <chrono>
#include <cstdio>
#include <thread>

#include "swarm/cli/cli.hpp"
#include "swarm/core/error.hpp"

int main(int argc, char** argv) {
  CLI::App app{"Try to write a topic (security tests).", "security_probe"};
  swarm::cli::DdsFlags dds;
  std::string topic, partition, log_level = "warn";
  double duration_s = 3;
  app.add_option("topic", topic)->required();
  app.add_option("--partition", partition);
  app.add_option("--duration", duration_s);
  swarm::cli::add_dds_flags(app, dds);
  swarm::cli::add_log_flag(app, log_level);
  return swarm::cli::run(app, argc, argv, [&] {
    swarm::cli::setup_logging(log_level);
    const auto* info = swarm::dds::find_topic(topic);
    if (!info) throw swarm::Error("unknown topic " + topic);
    auto p = swarm::dds::Participant::create(dds.options("security-probe"));
    swarm::dds::EndpointOptions eo;
    eo.partition = partition;
    swarm::dds::RawWriter w;
    try {
      w = p.raw_writer(topic, *info->type, eo);
    } catch (const swarm::Error& e) {
      std::printf("writer refused: %s\n", e.what());
      return 3;
    }
    void* msg = info->type->create();
    std::vector<std::uint8_t> cdr;
    info->type->encode(msg, cdr);
    info->type->destroy(msg);
    int written = 0;
    auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(static_cast<long>(duration_s * 1000));
    while (std::chrono::steady_clock::now() < end) {
      if (w.write_cdr(cdr)) ++written;
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    std::printf("wrote %d samples on %s [%s], %d readers matched\n", written, topic.c_str(), partition.c_str(), w.matched());
    return 0;
  });
}
