// Test helper: runs a program with its output in a file, bounded in time (killed by its pid,
// SIGINT first, then SIGKILL, if it overstays).
#pragma once

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <chrono>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

extern char** environ;

namespace swarm::render::test {

inline std::string bin(const std::string& name) { return std::string(SWARM_BIN_DIR) + "/" + name; }

inline std::string text_of(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

class Child {
 public:
  Child(const std::vector<std::string>& args, std::string out) : out_(std::move(out)) {
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 1, out_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&fa, 1, 2);
    int rc = posix_spawn(&pid_, argv[0], &fa, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&fa);
    EXPECT_EQ(rc, 0) << "cannot start " << args[0];
    if (rc != 0) pid_ = -1;
  }
  ~Child() {
    if (pid_ > 0) stop(std::chrono::seconds(3));
  }
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;

  // Waits up to `timeout`; then kills it. Returns the exit code, or -signal.
  int wait(std::chrono::milliseconds timeout) {
    if (pid_ <= 0) return -1000;
    auto deadline = std::chrono::steady_clock::now() + timeout;
    int status = 0;
    while (true) {
      if (waitpid(pid_, &status, WNOHANG) == pid_) break;
      if (std::chrono::steady_clock::now() > deadline) {
        ADD_FAILURE() << "child " << pid_ << " overstayed; killing it. Output:\n" << output();
        ::kill(pid_, SIGKILL);
        waitpid(pid_, &status, 0);
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    pid_ = -1;
    return WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
  }
  // SIGINT, then SIGKILL after `grace`.
  void stop(std::chrono::milliseconds grace) {
    if (pid_ <= 0) return;
    ::kill(pid_, SIGINT);
    auto deadline = std::chrono::steady_clock::now() + grace;
    int status = 0;
    while (waitpid(pid_, &status, WNOHANG) != pid_) {
      if (std::chrono::steady_clock::now() > deadline) {
        ::kill(pid_, SIGKILL);
        waitpid(pid_, &status, 0);
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    pid_ = -1;
  }
  std::string output() const { return text_of(out_); }

 private:
  std::string out_;
  pid_t pid_ = -1;
};

struct Result {
  int rc;
  std::string output;
};

// Runs to completion (at most `timeout`).
inline Result run(const std::vector<std::string>& args, const std::string& out,
                  std::chrono::milliseconds timeout = std::chrono::seconds(60)) {
  Child c(args, out);
  int rc = c.wait(timeout);
  return {rc, c.output()};
}

}  // namespace swarm::render::test
