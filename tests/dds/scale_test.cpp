// Discovery beyond the vendors' defaults: many participants in separate processes on one
// host (Fast DDS probes 4 participant ids by default, Cyclone 10), both vendors mixed.
// Every child publishes its id on a transient-local topic; one reader per vendor must see
// them all. The children are forked before the parent touches DDS, and stopped by PID.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <set>

#include "support/dds_helpers.hpp"
#include "swarm/msg/agent.hpp"

namespace swarm::dds {
namespace {

using namespace std::chrono_literals;
constexpr int kDomain = 150;
constexpr int kChildren = 24;  // half Fast DDS, half Cyclone DDS

[[noreturn]] void child(int id, Backend b) {
  prctl(PR_SET_PDEATHSIG, SIGKILL);  // never outlive the test
  auto p = Participant::create(test::options(b, kDomain, "scale-child"));
  EndpointOptions red;
  red.partition = "red";
  auto w = p.writer<msg::AgentState>(topic::kAgentState, red);
  msg::AgentState s;
  s.vehicle_id = static_cast<std::uint16_t>(id);
  s.decider = std::string(to_string(b));
  w.write(s);
  std::this_thread::sleep_for(60s);  // the parent stops us long before
  _exit(0);
}

TEST(Scale, TwentyFourProcessesOfBothVendorsAllDiscovered) {
  std::vector<pid_t> pids;
  for (int i = 0; i < kChildren; ++i) {
    pid_t pid = fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) child(i + 1, i % 2 ? Backend::cyclonedds : Backend::fastdds);
    pids.push_back(pid);
  }
  std::map<Backend, std::set<int>> seen;
  {
    std::vector<std::pair<Backend, Participant>> readers_p;
    std::vector<std::pair<Backend, Reader<msg::AgentState>>> readers;
    for (Backend b : {Backend::fastdds, Backend::cyclonedds}) {
      readers_p.emplace_back(b, Participant::create(test::options(b, kDomain, "scale-parent")));
      EndpointOptions red;
      red.partition = "red";
      readers.emplace_back(b, readers_p.back().second.reader<msg::AgentState>(topic::kAgentState, red));
    }
    test::eventually(
        [&] {
          for (auto& [b, r] : readers)
            while (auto s = r.take()) seen[b].insert(s->vehicle_id);
          return seen[Backend::fastdds].size() == kChildren && seen[Backend::cyclonedds].size() == kChildren;
        },
        60s);
  }
  for (pid_t pid : pids) kill(pid, SIGTERM);
  for (pid_t pid : pids) waitpid(pid, nullptr, 0);
  EXPECT_EQ(seen[Backend::fastdds].size(), static_cast<std::size_t>(kChildren)) << "the Fast DDS reader";
  EXPECT_EQ(seen[Backend::cyclonedds].size(), static_cast<std::size_t>(kChildren)) << "the Cyclone reader";
}

}  // namespace
}  // namespace swarm::dds
