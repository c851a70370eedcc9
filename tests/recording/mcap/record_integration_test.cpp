// The commands as separate processes over real DDS (loopback): `swarm record` records a
// talker on the other vendor; `swarm replay` plays the file to a reader here, which gets
// the same stream with the same timing; `swarm record` killed with -9 leaves a file whose
// complete chunks `swarm info` reads and `swarm record --recover` rescues.
// Domains 180..189. Every child is bounded in time and killed by its pid if it overstays.
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <chrono>
#include <fstream>
#include <mutex>
#include <sstream>
#include <thread>

#include "support/dds_helpers.hpp"
#include "mcap_test_files.hpp"
#include "swarm/dds/participant.hpp"
#include "swarm/mcap/reader.hpp"
#include "swarm/msg/command.hpp"

extern char** environ;

namespace swarm::mcap {
namespace {

using namespace std::chrono_literals;
using test::TempDir;

constexpr int kDomainBase = 180;

struct Child {
  pid_t pid = -1;
  std::string out;  // stdout and stderr go here
};

Child spawn(const std::vector<std::string>& args, const std::string& out) {
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&fa, 1, 2);
  Child c;
  c.out = out;
  int rc = posix_spawn(&c.pid, argv[0], &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  EXPECT_EQ(rc, 0) << "cannot start " << args[0];
  return c;
}

std::string text_of(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Waits for the child; kills it (by pid) after `timeout`. Returns the exit code, or -signal.
int wait_for(Child& c, std::chrono::milliseconds timeout) {
  auto deadline = std::chrono::steady_clock::now() + timeout;
  int status = 0;
  while (true) {
    pid_t r = waitpid(c.pid, &status, WNOHANG);
    if (r == c.pid) break;
    if (std::chrono::steady_clock::now() > deadline) {
      ADD_FAILURE() << "child " << c.pid << " overstayed; killing it. Output:\n" << text_of(c.out);
      kill(c.pid, SIGKILL);
      waitpid(c.pid, &status, 0);
      break;
    }
    std::this_thread::sleep_for(20ms);
  }
  c.pid = -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
}

std::string bin(const std::string& name) { return std::string(SWARM_BIN_DIR) + "/" + name; }

struct Recorded {
  std::uint64_t log_time_ns, publish_time_ns;
  std::vector<std::uint8_t> data;
};

// The tests use the fire-command topic: reliable and keep-all, so a sample written before the
// reader has discovered the writer is still delivered, and counts can be exact. (On a
// best-effort topic the first samples after a one-sided match can be lost to discovery.)
constexpr const char* kTopic = "swarm/cmd/fire";

std::vector<Recorded> recorded_in(const std::string& path, ReadStatus* status = nullptr) {
  Reader r(path);
  std::vector<Recorded> out;
  auto s = r.read_messages(ReadOrder::log_time, [&](const MessageView& v) {
    EXPECT_EQ(v.channel.topic, kTopic);
    out.push_back({v.message.log_time_ns, v.message.publish_time_ns, {v.message.data.begin(), v.message.data.end()}});
    return true;
  });
  if (status) *status = s;
  return out;
}

// The messages in the complete chunks of a file still being written (0 before it has a
// readable header): what a kill -9 now would leave.
std::size_t complete_messages(const std::string& path) {
  try {
    return recorded_in(path).size();
  } catch (const std::exception&) {
    return 0;
  }
}

class Arrivals {
 public:
  explicit Arrivals(dds::Participant& p) {
    reader_ = p.raw_reader(kTopic, msg::type_support<msg::FireCommand>(), {},
                           [this](std::span<const std::uint8_t> cdr, const dds::SampleInfo&) {
                             auto now = std::chrono::steady_clock::now();
                             std::lock_guard lock(m_);
                             got_.push_back({now, {cdr.begin(), cdr.end()}});
                             return std::string();
                           });
  }
  std::vector<std::pair<std::chrono::steady_clock::time_point, std::vector<std::uint8_t>>> got() {
    std::lock_guard lock(m_);
    return got_;
  }

 private:
  std::mutex m_;
  std::vector<std::pair<std::chrono::steady_clock::time_point, std::vector<std::uint8_t>>> got_;
  dds::RawReader reader_;
};

// A recorder (child process) on `recorder` records a talker here on `talker`; then a player
// (child) on `recorder` replays the file to a reader here on `talker`: both ways cross vendors.
void record_and_replay(const std::string& recorder, const std::string& talker, int domain) {
  TempDir dir;
  const auto file = dir.file("talk.mcap");
  auto rec = spawn({bin("swarm-record"), kTopic, "-o", file, "--duration", "20", "--chunk-age", "0.2",
                    "--backend", recorder, "--domain", std::to_string(domain), "--log-level", "debug"},
                   dir.file("record.log"));
  std::vector<std::vector<std::uint8_t>> sent;
  {
    auto p = dds::Participant::create(swarm::test::options(dds::parse_backend(talker), domain, "talker"));
    auto writer = p.writer<msg::FireCommand>(kTopic);
    ASSERT_TRUE(writer.wait_matched(1, 10s)) << text_of(rec.out);
    // Matching is one-sided: the recorder's reader (volatile) takes samples only once it has
    // matched this writer too, which its debug log says.
    ASSERT_TRUE(swarm::test::eventually(
        [&] { return text_of(rec.out).find("subscription-matched") != std::string::npos; }, 10s))
        << text_of(rec.out);
    for (unsigned i = 0; i < 60; ++i) {
      msg::FireCommand fire;
      fire.shooter_id = static_cast<std::uint16_t>(1 + i % 3);
      fire.target_id = static_cast<std::uint16_t>(i);
      fire.tick = i;
      fire.stamp_ns = 1000 + i;
      ASSERT_TRUE(writer.write(fire));
      sent.emplace_back();
      ASSERT_EQ(msg::cdr::encode(fire, sent.back()), "");
      std::this_thread::sleep_for(33ms);  // the talker's pace: the timing the replay keeps
    }
    // Every sample in a complete chunk (--chunk-age 0.2) before the recorder is stopped.
    EXPECT_TRUE(swarm::test::eventually([&] { return complete_messages(file) == sent.size(); }, 10s))
        << complete_messages(file) << " of " << sent.size() << " in complete chunks";
  }
  kill(rec.pid, SIGINT);  // Ctrl-C: the recorder closes the file cleanly
  ASSERT_EQ(wait_for(rec, 10s), 0) << text_of(rec.out);
  const auto log = text_of(rec.out);

  ReadStatus status;
  const auto recorded = recorded_in(file, &status);
  ASSERT_TRUE(status.ok) << status.message;
  ASSERT_EQ(recorded.size(), sent.size()) << log;
  for (std::size_t i = 0; i < recorded.size(); ++i) EXPECT_EQ(recorded[i].data, sent[i]) << "sample " << i;
  EXPECT_NE(log.find(std::to_string(recorded.size()) + " messages written"), std::string::npos) << log;
  EXPECT_NE(log.find("lost"), std::string::npos) << log;
  for (std::size_t i = 0; i < recorded.size(); ++i) {
    // publish_time is the talker's source timestamp: before the recorder received it.
    EXPECT_LE(recorded[i].publish_time_ns, recorded[i].log_time_ns + 5'000'000) << i;
    EXPECT_GE(recorded[i].publish_time_ns + 1'000'000'000, recorded[i].log_time_ns) << i;
  }

  // `swarm info` on the closed file.
  auto info = spawn({bin("swarm-info"), file}, dir.file("info.log"));
  ASSERT_EQ(wait_for(info, 10s), 0);
  const auto info_text = text_of(info.out);
  EXPECT_NE(info_text.find("swarm_idl::FireCommand"), std::string::npos) << info_text;
  EXPECT_NE(info_text.find("messages:    " + std::to_string(recorded.size())), std::string::npos) << info_text;
  EXPECT_EQ(info_text.find("warning"), std::string::npos) << info_text;

  // Replay onto the talker's vendor; a reader here gets the stream.
  auto p = dds::Participant::create(swarm::test::options(dds::parse_backend(talker), domain + 1, "replay-sink"));
  Arrivals arrivals(p);
  auto play = spawn({bin("swarm-replay"), file, "--backend", recorder, "--domain", std::to_string(domain + 1),
                     "--wait-match", "10", "--require-match", "--settle", "0.5"},
                    dir.file("replay.log"));
  ASSERT_EQ(wait_for(play, 20s), 0) << text_of(play.out);
  swarm::test::eventually([&] { return arrivals.got().size() >= recorded.size(); }, 2s);
  const auto got = arrivals.got();
  ASSERT_EQ(got.size(), recorded.size()) << text_of(play.out);
  for (std::size_t i = 0; i < got.size(); ++i) EXPECT_EQ(got[i].second, recorded[i].data) << "sample " << i;
  // The replay keeps the recorded timing: its samples come spread over the ~2 s the talker
  // took, not in a burst. How closely is a figure of the load (tests share the cores), which
  // bench/recorder_realtime.sh measures; this is a sanity bound only.
  const double replay_span_ms = std::chrono::duration<double, std::milli>(got.back().first - got.front().first).count();
  const double recorded_span_ms = static_cast<double>(recorded.back().log_time_ns - recorded.front().log_time_ns) * 1e-6;
  EXPECT_GT(replay_span_ms, recorded_span_ms / 2) << "recorded over " << recorded_span_ms << " ms";
}

TEST(mcap_record_integration, CycloneRecordsFastTalkerAndReplays) { record_and_replay("cyclone", "fast", kDomainBase); }

TEST(mcap_record_integration, FastRecordsCycloneTalkerAndReplays) {
  record_and_replay("fast", "cyclone", kDomainBase + 2);
}

// The commands on a closed file with one bit flipped in a middle chunk: `swarm info` alone
// trusts the summary; `--verify` names the chunk and exits 1; `swarm record --recover` keeps
// every other chunk and says which it dropped.
TEST(mcap_record_integration, InfoVerifyAndRecoverOnABitFlip) {
  TempDir dir;
  const auto good = dir.file("good.mcap"), bad = dir.file("bad.mcap"), out = dir.file("fixed.mcap");
  swarm::mcap::WriterOptions o;
  o.chunk_size_bytes = 700;
  swarm::mcap::test::write_pose_file(good, 300, o);
  swarm::mcap::Reader whole(good);
  ASSERT_GE(whole.chunk_indexes().size(), 6u);
  const auto middle = whole.chunk_indexes().at(whole.chunk_indexes().size() / 2);
  auto bytes = swarm::mcap::test::read_all(good);
  bytes[middle.chunk_start_offset + middle.chunk_length - middle.compressed_size / 2] ^= 0x02;
  swarm::mcap::test::write_all(bad, bytes);
  const auto at = "chunk at byte " + std::to_string(middle.chunk_start_offset);

  auto ok = spawn({bin("swarm-info"), "--verify", good}, dir.file("ok.log"));
  EXPECT_EQ(wait_for(ok, 10s), 0) << text_of(ok.out);
  EXPECT_NE(text_of(ok.out).find("every chunk's CRC checks out"), std::string::npos) << text_of(ok.out);
  auto plain = spawn({bin("swarm-info"), bad}, dir.file("plain.log"));
  EXPECT_EQ(wait_for(plain, 10s), 0) << text_of(plain.out);
  auto verify = spawn({bin("swarm-info"), "--verify", bad}, dir.file("verify.log"));
  EXPECT_EQ(wait_for(verify, 10s), 1) << text_of(verify.out);
  EXPECT_NE(text_of(verify.out).find(at), std::string::npos) << text_of(verify.out);
  auto rec = spawn({bin("swarm-record"), "--recover", bad, "-o", out}, dir.file("recover.log"));
  EXPECT_EQ(wait_for(rec, 10s), 0) << text_of(rec.out);
  EXPECT_NE(text_of(rec.out).find("dropped the corrupt " + at), std::string::npos) << text_of(rec.out);
  auto after = spawn({bin("swarm-info"), "--verify", out}, dir.file("after.log"));
  EXPECT_EQ(wait_for(after, 10s), 0) << text_of(after.out);
}

TEST(mcap_record_integration, KillDashNineKeepsEveryCompleteChunk) {
  TempDir dir;
  const int domain = kDomainBase + 4;
  const auto file = dir.file("killed.mcap");
  auto rec = spawn({bin("swarm-record"), kTopic, "-o", file, "--duration", "20", "--chunk-age", "0.2",
                    "--backend", "fast", "--domain", std::to_string(domain), "--log-level", "debug"},
                   dir.file("record.log"));
  auto p = dds::Participant::create(swarm::test::options(dds::Backend::cyclonedds, domain, "talker"));
  auto writer = p.writer<msg::FireCommand>(kTopic);
  ASSERT_TRUE(writer.wait_matched(1, 10s)) << text_of(rec.out);
  ASSERT_TRUE(swarm::test::eventually(
      [&] { return text_of(rec.out).find("subscription-matched") != std::string::npos; }, 10s))
      << text_of(rec.out);
  for (unsigned i = 0; i < 150; ++i) {
    msg::FireCommand fire;
    fire.tick = i;
    fire.stamp_ns = i;
    writer.write(fire);
    std::this_thread::sleep_for(10ms);  // the talker's pace: several chunks of --chunk-age
  }
  // Every sample in a complete chunk (--chunk-age 0.2), then the kill.
  EXPECT_TRUE(swarm::test::eventually([&] { return complete_messages(file) == 150; }, 10s)) << complete_messages(file);
  kill(rec.pid, SIGKILL);
  EXPECT_EQ(wait_for(rec, 5s), -SIGKILL);

  ReadStatus status;
  const auto survived = recorded_in(file, &status);
  EXPECT_FALSE(status.ok);
  EXPECT_TRUE(status.truncated) << status.message;
  EXPECT_EQ(survived.size(), 150u) << status.message;

  auto info = spawn({bin("swarm-info"), file}, dir.file("info.log"));
  ASSERT_EQ(wait_for(info, 10s), 0);
  const auto info_text = text_of(info.out);
  EXPECT_NE(info_text.find("warning: " + file + ": truncated"), std::string::npos) << info_text;
  EXPECT_NE(info_text.find("messages:    " + std::to_string(survived.size())), std::string::npos) << info_text;

  const auto fixed = dir.file("fixed.mcap");
  auto recover = spawn({bin("swarm-record"), "--recover", file, "-o", fixed}, dir.file("recover.log"));
  ASSERT_EQ(wait_for(recover, 10s), 0) << text_of(recover.out);
  EXPECT_NE(text_of(recover.out).find("recovered " + std::to_string(survived.size()) + " messages"),
            std::string::npos)
      << text_of(recover.out);
  Reader r(fixed);
  EXPECT_TRUE(r.has_summary());
  ReadStatus fixed_status;
  const auto again = recorded_in(fixed, &fixed_status);
  EXPECT_TRUE(fixed_status.ok) << fixed_status.message;
  ASSERT_EQ(again.size(), survived.size());
  for (std::size_t i = 0; i < again.size(); ++i) EXPECT_EQ(again[i].data, survived[i].data);
}

TEST(mcap_record_integration, CommandsRefuseBadInputClearly) {
  TempDir dir;
  const auto text = dir.file("notes.txt");
  std::ofstream(text) << "not a recording\n";
  auto info = spawn({bin("swarm-info"), text}, dir.file("info.log"));
  EXPECT_EQ(wait_for(info, 10s), 2);
  EXPECT_NE(text_of(info.out).find(text + ": not an MCAP file"), std::string::npos) << text_of(info.out);
  auto rec = spawn({bin("swarm-record"), "swarm/nope", "--backend", "inproc"}, dir.file("rec.log"));
  EXPECT_EQ(wait_for(rec, 10s), 2);
  EXPECT_NE(text_of(rec.out).find("unknown topic 'swarm/nope'"), std::string::npos) << text_of(rec.out);
  auto comp = spawn({bin("swarm-record"), "-a", "--compression", "gzip", "--backend", "inproc", "-o", dir.file("x.mcap")},
                    dir.file("comp.log"));
  EXPECT_EQ(wait_for(comp, 10s), 2);
  EXPECT_NE(text_of(comp.out).find("unknown compression 'gzip'"), std::string::npos) << text_of(comp.out);
  auto play = spawn({bin("swarm-replay"), dir.file("missing.mcap"), "--backend", "inproc"}, dir.file("play.log"));
  EXPECT_EQ(wait_for(play, 10s), 2);
  EXPECT_NE(text_of(play.out).find("cannot open"), std::string::npos) << text_of(play.out);
  for (const char* cmd : {"swarm-record", "swarm-replay", "swarm-info"}) {
    auto help = spawn({bin(cmd), "--help"}, dir.file("help.log"));
    EXPECT_EQ(wait_for(help, 10s), 0) << cmd;
    EXPECT_NE(text_of(help.out).find("Usage"), std::string::npos) << cmd;
  }
}

}  // namespace
}  // namespace swarm::mcap
