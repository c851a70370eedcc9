#include "supervisor.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <spdlog/spdlog.h>

#include <chrono>
#include <cstring>
#include <fstream>
#include <thread>

#include "swarm/cli/cli.hpp"
#include "swarm/core/error.hpp"

extern char** environ;

namespace swarm::launch {
namespace {

using namespace std::chrono_literals;

// The launcher's environment with `env` set on top, as "NAME=VALUE" strings.
std::vector<std::string> child_environment(const std::vector<std::pair<std::string, std::string>>& env) {
  std::vector<std::string> out;
  for (char** e = environ; *e; ++e) {
    std::string entry = *e;
    bool replaced = false;
    for (const auto& [k, v] : env) replaced = replaced || entry.rfind(k + "=", 0) == 0;
    if (!replaced) out.push_back(std::move(entry));
  }
  for (const auto& [k, v] : env) out.push_back(k + "=" + v);
  return out;
}

std::vector<char*> c_strings(std::vector<std::string>& strings) {
  std::vector<char*> out;
  for (auto& s : strings) out.push_back(s.data());
  out.push_back(nullptr);
  return out;
}

pid_t start(const Process& p) {
  // Built before fork: the child only calls async-signal-safe functions.
  auto args = p.argv;
  auto env = child_environment(p.env);
  auto argv = c_strings(args);
  auto envp = c_strings(env);
  pid_t pid = fork();
  if (pid < 0) throw Error("fork failed");
  if (pid == 0) {
    prctl(PR_SET_PDEATHSIG, SIGTERM);  // no orphans, even if launch is killed
    int fd = open(p.log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
      dup2(fd, 1);
      dup2(fd, 2);
      close(fd);
    }
    execve(argv[0], argv.data(), envp.data());
    _exit(127);
  }
  return pid;
}

// SIGTERM to every child whose name passes `which`; SIGKILL to those still there after 3 s.
template <class Which>
void stop(std::vector<Child>& children, Which which) {
  for (auto& c : children)
    if (c.running && which(c)) kill(c.pid, SIGTERM);
  auto deadline = std::chrono::steady_clock::now() + 3s;
  for (;;) {
    bool any = false;
    for (auto& c : children) {
      if (!c.running || !which(c)) continue;
      if (waitpid(c.pid, &c.status, WNOHANG) == c.pid) {
        c.running = false;
      } else {
        any = true;
      }
    }
    if (!any) return;
    if (std::chrono::steady_clock::now() > deadline) {
      for (auto& c : children)
        if (c.running && which(c)) {
          spdlog::warn("launch: {} (pid {}) did not stop on SIGTERM; killing it", c.name, c.pid);
          kill(c.pid, SIGKILL);
          waitpid(c.pid, &c.status, 0);
          c.running = false;
        }
      return;
    }
    std::this_thread::sleep_for(20ms);
  }
}

// Whether the run ends now that child `c` ended; sets `rc` on failure.
bool ended(const Child& c, bool keep_going, int& rc) {
  if (c.essential) {
    if (!(WIFEXITED(c.status) && WEXITSTATUS(c.status) == 0)) {
      spdlog::error("launch: {} ended with {} (see {})", c.name, describe_exit(c.status), c.log);
      rc = cli::kExitFailed;
    }
    return true;
  }
  spdlog::error("launch: {} (pid {}) died unexpectedly: {} (see {})", c.name, c.pid, describe_exit(c.status), c.log);
  // --keep-going lets the matches go on past a dead agent (its vehicle brakes) or command
  // center (its agents decide on P^t until one is back): the run still succeeds. A dead
  // recorder loses what was asked for, so the run fails, although the matches go on.
  if (keep_going && c.name != "record") return false;
  rc = cli::kExitFailed;
  if (keep_going) spdlog::error("launch: the run fails: the recording stopped; the matches go on (--keep-going)");
  return !keep_going;
}

}  // namespace

std::vector<Child> start_all(const std::vector<Process>& processes, const std::string& pids_file) {
  std::vector<Child> children;
  for (const auto& p : processes) {
    pid_t pid = start(p);
    children.push_back({p.name, pid, p.log, p.essential});
    std::ofstream(pids_file, std::ios::app) << p.name << " " << pid << "\n";
    spdlog::debug("launch: {} is pid {}", p.name, pid);
  }
  return children;
}

int supervise(std::vector<Child>& children, const WatchOptions& o, const std::atomic<bool>& stop) {
  auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(static_cast<long>(o.timeout_s * 1000));
  int rc = cli::kExitOk;
  bool done = false;
  while (!done) {
    if (stop) {
      spdlog::warn("launch: interrupted; stopping every process");
      return cli::kExitFailed;
    }
    if (std::chrono::steady_clock::now() > deadline) {
      spdlog::error("launch: {} s timeout; stopping every process", o.timeout_s);
      return cli::kExitFailed;
    }
    for (auto& c : children) {
      if (!c.running || waitpid(c.pid, &c.status, WNOHANG) != c.pid) continue;
      c.running = false;
      done = ended(c, o.keep_going, rc) || done;
    }
    std::this_thread::sleep_for(50ms);
  }
  return rc;
}

void stop_all(std::vector<Child>& children) {
  stop(children, [](const Child& c) { return c.name != "record"; });
  stop(children, [](const Child&) { return true; });
}

std::string describe_exit(int status) {
  if (WIFEXITED(status)) return fmt::format("exit code {}", WEXITSTATUS(status));
  if (WIFSIGNALED(status)) return fmt::format("signal {} ({})", WTERMSIG(status), strsignal(WTERMSIG(status)));
  return "unknown status";
}

}  // namespace swarm::launch
