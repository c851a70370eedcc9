// The recorder and the player on the in-process transport (no sockets): what is published
// is what is recorded, per topic and partition; files split; a replay reproduces the stream
// (topics, order, contents, timing).
#include "swarm/mcap/recorder.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <mutex>

#include "support/dds_helpers.hpp"
#include "support/fill.hpp"
#include "mcap_test_files.hpp"
#include "swarm/core/error.hpp"
#include "swarm/mcap/player.hpp"
#include "swarm/mcap/topic_selection.hpp"
#include "swarm/msg/messages.hpp"

namespace swarm::mcap {
namespace {

using namespace std::chrono_literals;
using test::TempDir;

constexpr int kDomainBase = 190;  // 190..199: this binary; the integration test uses 180..189

dds::Participant participant(int domain, const char* name) {
  return dds::Participant::create(swarm::test::options(dds::Backend::inproc, domain, name));
}

std::uint64_t received_total(const Recorder& r) {
  std::uint64_t n = 0;
  for (const auto& c : r.counts().channels) n += c.received;
  return n;
}

TEST(mcap_recorder, RecordsEveryTopicAndPartition) {
  TempDir dir;
  const int domain = swarm::test::fresh_domain(kDomainBase);
  auto rec_p = participant(domain, "recorder");
  auto pub_p = participant(domain, "publisher");
  RecorderOptions ro;
  ro.topics = select_topics({false, {"swarm/mocap/pose", "swarm/team/signal"}, ""});
  ro.output = dir.file("rec.mcap");
  ro.writer.chunk_size_bytes = 2048;
  Recorder recorder(rec_p, ro);
  ASSERT_EQ(recorder.files(), std::vector<std::string>{dir.file("rec.mcap")});

  auto poses = pub_p.writer<msg::VehiclePose>(dds::topic::kMocapPose);
  dds::EndpointOptions red, blue;
  red.partition = "red";
  blue.partition = "blue";
  auto red_signal = pub_p.writer<msg::TeamSignal>(dds::topic::kTeamSignal, red);
  auto blue_signal = pub_p.writer<msg::TeamSignal>(dds::topic::kTeamSignal, blue);
  for (unsigned i = 0; i < 200; ++i) poses.register_instance(swarm::test::filled<msg::VehiclePose>(i + 1));  // a vehicle each
  ASSERT_TRUE(poses.wait_matched(1, 5s));
  ASSERT_TRUE(red_signal.wait_matched(1, 5s));
  ASSERT_TRUE(blue_signal.wait_matched(1, 5s));
  std::vector<msg::VehiclePose> sent_poses;
  std::vector<msg::TeamSignal> sent_red, sent_blue;
  for (unsigned i = 0; i < 200; ++i) {
    sent_poses.push_back(swarm::test::filled<msg::VehiclePose>(i + 1));
    ASSERT_TRUE(poses.write(sent_poses.back()));
    if (i % 4 == 0) {
      sent_red.push_back(swarm::test::filled<msg::TeamSignal>(1000 + i));
      ASSERT_TRUE(red_signal.write(sent_red.back()));
    }
    if (i % 5 == 0) {
      sent_blue.push_back(swarm::test::filled<msg::TeamSignal>(2000 + i));
      ASSERT_TRUE(blue_signal.write(sent_blue.back()));
    }
  }
  const auto expected = sent_poses.size() + sent_red.size() + sent_blue.size();
  ASSERT_TRUE(swarm::test::eventually([&] { return received_total(recorder) == expected; }, 5s))
      << received_total(recorder) << " of " << expected;
  recorder.stop();
  ASSERT_EQ(recorder.error(), "");
  auto counts = recorder.counts();
  ASSERT_EQ(counts.channels.size(), 3u);  // pose, signal/red, signal/blue
  for (const auto& c : counts.channels) {
    EXPECT_EQ(c.received, c.written) << c.topic << " " << c.partition;
    EXPECT_EQ(c.dropped, 0u);
  }

  Reader r(dir.file("rec.mcap"));
  ASSERT_TRUE(r.has_summary());
  std::map<std::string, std::vector<std::vector<std::uint8_t>>> by_channel;
  std::uint64_t last_seq_pose = 0;
  auto status = r.read_messages(ReadOrder::file, [&](const MessageView& v) {
    const auto& part = v.channel.metadata.at("partition");
    by_channel[v.channel.topic + "/" + part].emplace_back(v.message.data.begin(), v.message.data.end());
    EXPECT_NE(v.message.publish_time_ns, 0u);
    EXPECT_NE(v.message.log_time_ns, 0u);
    if (v.channel.topic == dds::topic::kMocapPose) {
      EXPECT_EQ(v.message.sequence, last_seq_pose + 1);
      last_seq_pose = v.message.sequence;
    }
    return true;
  });
  ASSERT_TRUE(status.ok) << status.message;
  for (const auto& [id, ch] : r.channels()) {
    const auto* t = dds::find_topic(ch.topic);
    ASSERT_NE(t, nullptr);
    EXPECT_EQ(ch.metadata.at("qos"), dds::describe(t->qos));
    EXPECT_EQ(r.schemas().at(ch.schema_id).name, t->type->name);
    EXPECT_EQ(r.schemas().at(ch.schema_id).encoding, "omgidl");
  }
  auto check = [&]<class T>(const std::string& key, const std::vector<T>& sent) {
    SCOPED_TRACE(key);
    const auto& got = by_channel[key];
    ASSERT_EQ(got.size(), sent.size());
    for (std::size_t i = 0; i < sent.size(); ++i) {
      T out;
      ASSERT_EQ(msg::cdr::decode(got[i], out), "");
      EXPECT_EQ(out, sent[i]);
    }
  };
  check(std::string(dds::topic::kMocapPose) + "/", sent_poses);
  check(std::string(dds::topic::kTeamSignal) + "/red", sent_red);
  check(std::string(dds::topic::kTeamSignal) + "/blue", sent_blue);
}

TEST(mcap_recorder, SplitsBySizeIntoValidFiles) {
  TempDir dir;
  const int domain = swarm::test::fresh_domain(kDomainBase);
  auto rec_p = participant(domain, "recorder");
  auto pub_p = participant(domain, "publisher");
  RecorderOptions ro;
  ro.topics = select_topics({false, {}, "swarm/mocap/.*"});
  ro.output = dir.path().string() + "/parts";
  ro.split_size_bytes = 8192;
  ro.writer.chunk_size_bytes = 1024;
  Recorder recorder(rec_p, ro);
  auto poses = pub_p.writer<msg::VehiclePose>(dds::topic::kMocapPose);
  for (unsigned i = 0; i < 1000; ++i) poses.register_instance(swarm::test::filled<msg::VehiclePose>(i + 1));
  ASSERT_TRUE(poses.wait_matched(1, 5s));
  for (unsigned i = 0; i < 1000; ++i) ASSERT_TRUE(poses.write(swarm::test::filled<msg::VehiclePose>(i + 1)));
  ASSERT_TRUE(swarm::test::eventually([&] { return received_total(recorder) == 1000; }, 5s));
  recorder.stop();
  auto files = recorder.files();
  ASSERT_GT(files.size(), 3u);
  std::uint64_t total = 0;
  for (std::size_t i = 0; i < files.size(); ++i) {
    SCOPED_TRACE(files[i]);
    std::string part = std::to_string(i);
    part = "_" + std::string(3 - std::min<std::size_t>(3, part.size()), '0') + part + ".mcap";
    EXPECT_NE(files[i].find(part), std::string::npos);
    Reader r(files[i]);
    EXPECT_TRUE(r.has_summary());
    EXPECT_EQ(r.channels().size(), 1u);
    std::vector<test::Got> got;
    EXPECT_TRUE(test::read_all_messages(r, got).ok);
    if (i + 1 < files.size()) {
      EXPECT_GE(std::filesystem::file_size(files[i]), 8192u);
    }
    total += got.size();
  }
  EXPECT_EQ(total, 1000u);
}

TEST(mcap_recorder, BadSelectionsAreClearErrors) {
  auto message = [](const TopicSelection& s) {
    try {
      select_topics(s);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message({false, {"swarm/nope"}, ""}).find("unknown topic 'swarm/nope'"), std::string::npos);
  EXPECT_NE(message({false, {}, "("}).find("--regex '('"), std::string::npos);
  EXPECT_NE(message({false, {}, "nothing/.*"}).find("matches no topic"), std::string::npos);
  EXPECT_NE(message({}).find("nothing to record"), std::string::npos);
  EXPECT_EQ(select_topics({true, {}, ""}).size(), dds::topics().size());
}

// A file with known timing: poses every 20 ms, team signals (red) every 50 ms.
struct Recorded {
  std::string topic, partition;
  std::uint64_t log_time_ns;
  std::vector<std::uint8_t> data;
};

std::vector<Recorded> write_timed_file(const std::string& path) {
  std::vector<Recorded> out;
  Writer w(path);
  auto pose_schema = test::add_pose_schema(w);
  const auto& sig = msg::type_support<msg::TeamSignal>();
  std::string idl = sig.idl();
  auto sig_schema = w.add_schema(sig.name, "omgidl", {reinterpret_cast<const std::uint8_t*>(idl.data()), idl.size()});
  auto pose_ch = w.add_channel(pose_schema, dds::topic::kMocapPose, "cdr", {{"partition", ""}});
  auto sig_ch = w.add_channel(sig_schema, dds::topic::kTeamSignal, "cdr", {{"partition", "red"}});
  const std::uint64_t t0 = 1'700'000'000'000'000'000ull;
  for (unsigned ms = 0; ms <= 1000; ms += 10) {
    const std::uint64_t t = t0 + ms * 1'000'000ull;
    if (ms % 20 == 0) {
      auto d = test::pose_cdr(ms);
      w.write({pose_ch, ms, t, t, d});
      out.push_back({std::string(dds::topic::kMocapPose), "", t, d});
    }
    if (ms % 50 == 0) {
      std::vector<std::uint8_t> d;
      EXPECT_EQ(msg::cdr::encode(swarm::test::filled<msg::TeamSignal>(ms + 1), d), "");
      w.write({sig_ch, ms, t, t, d});
      out.push_back({std::string(dds::topic::kTeamSignal), "red", t, d});
    }
  }
  return out;
}

struct Arrival {
  std::string topic;
  std::chrono::steady_clock::time_point at;
  std::vector<std::uint8_t> data;
};

class Sink {
 public:
  Sink(dds::Participant& p) {
    dds::EndpointOptions red;
    red.partition = "red";
    readers_.push_back(p.raw_reader(dds::topic::kMocapPose, msg::type_support<msg::VehiclePose>(), {},
                                    callback(std::string(dds::topic::kMocapPose))));
    readers_.push_back(p.raw_reader(dds::topic::kTeamSignal, msg::type_support<msg::TeamSignal>(), red,
                                    callback(std::string(dds::topic::kTeamSignal))));
  }
  std::vector<Arrival> arrivals() {
    std::lock_guard lock(m_);
    return got_;
  }
  std::size_t size() {
    std::lock_guard lock(m_);
    return got_.size();
  }

 private:
  dds::RawReader::BytesCallback callback(std::string topic) {
    return [this, topic](std::span<const std::uint8_t> cdr, const dds::SampleInfo&) {
      auto now = std::chrono::steady_clock::now();
      std::lock_guard lock(m_);
      got_.push_back({topic, now, {cdr.begin(), cdr.end()}});
      return std::string();
    };
  }
  std::mutex m_;
  std::vector<Arrival> got_;
  std::vector<dds::RawReader> readers_;
};

// The replay's timing, as a test can check it on shared cores: message i is due
// (log_time_i - log_time_0) / rate after play() began, and a sleep never ends early, so none
// may arrive before its time (the in-process transport delivers inside write()). How late
// they come is a figure of the load: bench/recorder_realtime.sh measures it. Returns the
// index of the first message that came early, or -1.
long first_early(const std::vector<Arrival>& got, const std::vector<Recorded>& want, double rate,
                 std::chrono::steady_clock::time_point play_began) {
  for (std::size_t i = 0; i < got.size() && i < want.size(); ++i) {
    const double real_ms = std::chrono::duration<double, std::milli>(got[i].at - play_began).count();
    const double due_ms = static_cast<double>(want[i].log_time_ns - want[0].log_time_ns) * 1e-6 / rate;
    if (real_ms < due_ms - 1e-3) return static_cast<long>(i);
  }
  return -1;
}

TEST(mcap_player, ReplayReproducesTopicsOrderContentsAndTiming) {
  TempDir dir;
  const auto path = dir.file("timed.mcap");
  const auto recorded = write_timed_file(path);
  const int domain = swarm::test::fresh_domain(kDomainBase);
  auto sink_p = participant(domain, "sink");
  auto play_p = participant(domain, "player");
  Sink sink(sink_p);
  Player player(play_p, path, {});
  auto missing = player.wait_for_subscribers();
  EXPECT_TRUE(missing.empty()) << (missing.empty() ? "" : missing.front());
  std::atomic<bool> stop{false};
  const auto began = std::chrono::steady_clock::now();
  auto status = player.play(stop);
  ASSERT_TRUE(status.ok) << status.message;
  ASSERT_TRUE(swarm::test::eventually([&] { return sink.size() == recorded.size(); }, 2s));
  auto got = sink.arrivals();
  for (std::size_t i = 0; i < got.size(); ++i) {
    EXPECT_EQ(got[i].topic, recorded[i].topic) << i;
    EXPECT_EQ(got[i].data, recorded[i].data) << i;
  }
  // The file spans 1 s: a replay without timing would write it all at once.
  EXPECT_EQ(first_early(got, recorded, 1.0, began), -1);
  for (const auto& c : player.channels()) EXPECT_EQ(c.skipped, "") << c.topic;
}

TEST(mcap_player, RateStartOffsetAndTopicFilter) {
  TempDir dir;
  const auto path = dir.file("timed.mcap");
  const auto recorded = write_timed_file(path);
  const int domain = swarm::test::fresh_domain(kDomainBase);
  auto sink_p = participant(domain, "sink");
  auto play_p = participant(domain, "player");
  Sink sink(sink_p);
  PlayerOptions po;
  po.rate = 10;
  po.start_offset_s = 0.5;
  po.topics = {std::string(dds::topic::kMocapPose)};
  Player player(play_p, path, po);
  std::atomic<bool> stop{false};
  const auto began = std::chrono::steady_clock::now();
  ASSERT_TRUE(player.play(stop).ok);
  const auto took = std::chrono::steady_clock::now() - began;
  std::vector<Recorded> want;
  for (const auto& r : recorded)
    if (r.topic == dds::topic::kMocapPose && r.log_time_ns - recorded[0].log_time_ns >= 500'000'000ull)
      want.push_back(r);
  ASSERT_TRUE(swarm::test::eventually([&] { return sink.size() == want.size(); }, 2s)) << sink.size();
  auto got = sink.arrivals();
  for (std::size_t i = 0; i < got.size(); ++i) EXPECT_EQ(got[i].data, want[i].data) << i;
  // 0.5 s of file at 10x: 50 ms, none early. The upper bound is a sanity check, not a
  // timing figure: played at rate 1, the same half second could not take less than 500 ms.
  EXPECT_EQ(first_early(got, want, 10.0, began), -1);
  EXPECT_LT(took, 500ms) << "the rate is not applied";
  try {
    PlayerOptions bad;
    bad.topics = {"swarm/nope"};
    Player p(play_p, path, bad);
    FAIL() << "accepted an unknown topic";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("no channel 'swarm/nope'"), std::string::npos) << e.what();
  }
}

TEST(mcap_player, UnknownTopicUsesTheRecordedQos) {
  TempDir dir;
  const auto path = dir.file("custom.mcap");
  {
    Writer w(path);
    auto schema = test::add_pose_schema(w);
    dds::Qos q = dds::qos::command();
    auto ch = w.add_channel(schema, "lab/custom/pose", "cdr", {{"qos", dds::describe(q)}, {"partition", ""}});
    auto bad = w.add_channel(schema, "lab/other/pose", "cdr", {{"qos", "fast please"}});
    for (unsigned i = 0; i < 5; ++i) {
      auto d = test::pose_cdr(i);
      w.write({ch, i, 1000 + i * 1000, 1000, d});
      w.write({bad, i, 1000 + i * 1000, 1000, d});
    }
  }
  const int domain = swarm::test::fresh_domain(kDomainBase);
  auto sink_p = participant(domain, "sink");
  auto play_p = participant(domain, "player");
  dds::EndpointOptions eo;
  eo.qos = dds::qos::command();
  std::atomic<int> n{0};
  auto reader = sink_p.raw_reader("lab/custom/pose", msg::type_support<msg::VehiclePose>(), eo,
                                  [&](std::span<const std::uint8_t>, const dds::SampleInfo&) {
                                    ++n;
                                    return std::string();
                                  });
  Player player(play_p, path, {});
  std::atomic<bool> stop{false};
  player.play(stop);
  EXPECT_TRUE(swarm::test::eventually([&] { return n == 5; }, 2s)) << n;
  ASSERT_EQ(player.channels().size(), 2u);
  EXPECT_EQ(player.channels()[0].skipped, "");
  EXPECT_NE(player.channels()[1].skipped.find("fast please"), std::string::npos) << player.channels()[1].skipped;
}

}  // namespace
}  // namespace swarm::mcap
