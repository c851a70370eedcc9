// What the benchmarks share for their child processes and participants.
#pragma once

#include <fcntl.h>
#include <fmt/format.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "swarm/core/error.hpp"
#include "swarm/dds/participant.hpp"

extern char** environ;

namespace swarm::bench {

// `network`: a built-in profile, "loopback" (the default) or "shm".
inline dds::ParticipantOptions participant_options(dds::Backend b, int domain, const std::string& name,
                                                   const std::string& network = "loopback") {
  dds::ParticipantOptions o;
  o.backend = b;
  o.domain_id = domain;
  o.name = name;
  o.network = dds::load_profile(network);
  return o;
}

// This program's own path (a benchmark starts itself as the other side of a pair).
inline std::string self_exe() {
  std::error_code ec;
  return std::filesystem::read_symlink("/proc/self/exe", ec).string();
}

// Starts argv[0] (searched on PATH) with `argv`; its stdout and stderr into `out_file` when one is given.
inline pid_t spawn(std::vector<std::string> argv, const std::string& out_file = "") {
  std::vector<char*> args;
  for (auto& a : argv) args.push_back(a.data());
  args.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  if (!out_file.empty()) {
    posix_spawn_file_actions_addopen(&fa, 1, out_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&fa, 1, 2);
  }
  pid_t pid = 0;
  const int rc = posix_spawnp(&pid, args[0], &fa, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) throw Error(fmt::format("cannot start {}", argv[0]));
  return pid;
}

// Waits for `pid` to end by itself for up to `timeout`, then ends it (SIGTERM); its exit
// code, -1 if it had to be stopped or did not exit normally.
inline int reap(pid_t pid, std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  int status = 0;
  while (std::chrono::steady_clock::now() < end) {
    if (waitpid(pid, &status, WNOHANG) == pid) return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  kill(pid, SIGTERM);
  waitpid(pid, &status, 0);
  return -1;
}

}  // namespace swarm::bench
