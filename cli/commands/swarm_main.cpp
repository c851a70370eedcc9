// `swarm`: the umbrella command. Like git, `swarm VERB ARGS...` runs the program
// swarm-VERB from the same folder, so each node links only what it needs.
#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

namespace {

struct Verb {
  const char* name;
  const char* help;
};

// Known verbs, in the order `swarm --help` shows them. Later nodes add theirs here.
constexpr Verb kVerbs[] = {
    {"launch", "run a manifest's matches: the bridge and one process per agent, with a result table"},
    {"security", "DDS Security for a fleet: security init (CAs, certificates, signed permissions), security verify"},
    {"alive", "which vehicles are up, down or destroyed, from their agents' states (a base station's view)"},
    {"discovery-server", "the Fast DDS discovery server of a LAN profile with 'discovery: server'"},
    {"agent", "one vehicle's PFSM decision making as its own DDS participant"},
    {"play", "matches between deciders in process (no DDS): win rates, jitter, deadlock"},
    {"train", "train the network (or PFSM-RL's linear policy) with PPO against the FSM, in process or with --workers"},
    {"rollout", "a rollout worker for `swarm train --workers`: plays the learner's matches, sends trajectories"},
    {"center", "a team's command center: serves each agent's transition matrix P from the network"},
    {"eval", "the paper's ablation: four deciders x team sizes, win rates, jitter, deadlock, plots"},
    {"demo", "two participants on different DDS vendors talking (the quick check)"},
    {"topics", "list the topics, their types and QoS"},
    {"echo", "print the samples of a topic as text"},
    {"bench", "benchmarks: bench latency (round trip per vendor pair), bench throughput (bursts per vendor pair, with ddsperf), bench sim (steps/s, ticks/s), bench perception"},
    {"record", "record topics into MCAP files (--recover rescues a cut-off file)"},
    {"replay", "publish an MCAP recording with its recorded timing"},
    {"info", "describe an MCAP file: time span, topics, types, counts, rates"},
    {"render", "draw a recording as video or PNG frames, and PFSM state timelines"},
    {"view", "watch live: every topic over the Foxglove WebSocket protocol, a scene, a browser page"},
    {"bridge", "the sim bridge: a simulated world on DDS in place of the hardware"},
    {"sim", "headless matches in process with scripted vehicles (quick checks)"},
    {"scripted", "scripted vehicles over DDS, answering the bridge's clock"},
    {"perception", "AprilTag localisation of one camera: vehicle poses on swarm/perception/pose"},
};

std::filesystem::path self_dir() {
  std::error_code ec;
  auto p = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::filesystem::path(".") : p.parent_path();
}

void usage(FILE* out) {
  std::fprintf(out,
               "usage: swarm <command> [options]\n\n"
               "Swarm confrontation middleware on DDS (Fast DDS and Cyclone DDS).\n\ncommands:\n");
  for (const auto& v : kVerbs) std::fprintf(out, "  %-10s %s\n", v.name, v.help);
  std::fprintf(out,
               "\n`swarm <command> --help` describes a command. Every DDS command takes\n"
               "--backend fast|cyclone|inproc, --domain N and --network PROFILE (default: loopback).\n");
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || !std::strcmp(argv[1], "--help") || !std::strcmp(argv[1], "-h") ||
      !std::strcmp(argv[1], "help")) {
    usage(stdout);
    return argc < 2 ? 2 : 0;
  }
  if (!std::strcmp(argv[1], "--version")) {
    std::printf("swarm %s (IDL %s)\n", SWARM_VERSION, SWARM_IDL_HASH);
    return 0;
  }
  std::string verb = argv[1];
  auto program = self_dir() / ("swarm-" + verb);
  if (verb.find('/') != std::string::npos || !std::filesystem::exists(program)) {
    std::fprintf(stderr, "swarm: '%s' is not a swarm command (looked for %s). See 'swarm --help'.\n",
                 verb.c_str(), program.c_str());
    return 2;
  }
  std::vector<char*> args;
  std::string name = "swarm " + verb;
  args.push_back(name.data());
  for (int i = 2; i < argc; ++i) args.push_back(argv[i]);
  args.push_back(nullptr);
  execv(program.c_str(), args.data());
  std::fprintf(stderr, "swarm: cannot run %s: %s\n", program.c_str(), std::strerror(errno));
  return 126;
}
