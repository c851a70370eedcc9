// Starts, watches and stops the processes of a launch plan (plan.hpp): each child's stdout
// and stderr go to its log, it dies with the launcher (PR_SET_PDEATHSIG), and "NAME PID"
// lines in the run folder's pids.txt let scripts find it. Single-threaded; the caller owns
// the children and must stop them (stop_all) before it returns.
#pragma once

#include <sys/types.h>

#include <atomic>
#include <string>
#include <vector>

#include "swarm/launch/plan.hpp"

namespace swarm::launch {

struct Child {
  std::string name;
  pid_t pid = 0;
  std::string log;
  bool essential = false;  // the bridge: when it ends, the run ends
  bool running = true;
  int status = 0;  // waitpid's, once it ended
};

// Starts `processes` in order; after each start appends its line to `pids_file`.
// Throws swarm::Error when fork fails (the children started so far die with the launcher).
std::vector<Child> start_all(const std::vector<Process>& processes, const std::string& pids_file);

struct WatchOptions {
  double timeout_s = 1800;  // then every process is stopped and the run failed
  bool keep_going = false;  // a child other than the bridge that dies is reported, and the run goes on
};

// Waits until the essential child ends, a child dies (unless keep_going), the timeout passes
// or `stop` is set (Ctrl-C); reports why. Returns cli's exit code: 0 when the bridge ended well.
int supervise(std::vector<Child>& children, const WatchOptions& o, const std::atomic<bool>& stop);

// SIGTERM to every child still running, SIGKILL to those still there after 3 s; the recorder
// last, so that it gets what the others write as they stop.
void stop_all(std::vector<Child>& children);

// "exit code 1", "signal 9 (Killed)".
std::string describe_exit(int status);

}  // namespace swarm::launch
