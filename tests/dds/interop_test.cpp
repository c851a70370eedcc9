// Fast DDS <-> Cyclone DDS: every message type, both directions, every field intact; and
// every type through idlc's generated C code, which checks the structs against the IDL
// from Cyclone's side (its deserialiser validates our bytes against the IDL's ops).
#include <gtest/gtest.h>

#include <optional>
#include <thread>

#include <dds/dds.h>

#include "support/dds_helpers.hpp"
#include "support/fill.hpp"
#include "Agent.h"
#include "Camera.h"
#include "Command.h"
#include "Sensing.h"
#include "Training.h"
#include "World.h"
#include "swarm/msg/messages.hpp"

namespace swarm::dds {
namespace {

using namespace std::chrono_literals;
constexpr int kDomainBase = 110;

EndpointOptions reliable() {
  EndpointOptions o;
  o.qos = qos::command();
  return o;
}

template <class T>
void exchange(Participant& from, Participant& to, const std::string& topic, unsigned seed) {
  auto w = from.writer<T>(topic, reliable());
  auto r = to.reader<T>(topic, reliable());
  ASSERT_TRUE(w.wait_matched(1, 10s)) << topic;
  ASSERT_TRUE(r.wait_matched(1, 10s)) << topic;
  const T in = test::filled<T>(seed);
  // Written again until one arrives: a volatile Cyclone reader drops data from a Fast DDS
  // writer that reaches it before the writer's first heartbeat, although both sides already
  // report the match (ros2/rmw_cyclonedds#367); about one run in ten lost its first sample.
  std::optional<T> out;
  test::eventually(
      [&] {
        if (!w.write(in)) return false;
        return (out = r.take_wait(200ms)).has_value();
      },
      10s);
  ASSERT_TRUE(out) << topic << ": nothing arrived";
  EXPECT_EQ(*out, in) << topic;
}

TEST(Interop, EveryTypeBothWaysWithEveryField) {
  int domain = test::fresh_domain(kDomainBase);
  auto fast = Participant::create(test::options(Backend::fastdds, domain, "fast"));
  auto cyclone = Participant::create(test::options(Backend::cyclonedds, domain, "cyclone"));
  test::for_each_type<msg::AllMessages>([&]<class T>() {
    std::string name(msg::type_support<T>().name.substr(11));  // after "swarm_idl::"
    exchange<T>(fast, cyclone, "interop/fast_to_cyclone/" + name, 3);
    exchange<T>(cyclone, fast, "interop/cyclone_to_fast/" + name, 5);
  });
}

// A Cyclone burst crosses the network when write_all returns: Cyclone holds a burst's
// samples in its write batch, and best effort has no repair to bring a held sample later,
// so a burst arrives whole within its own round only if write_all flushed it (a held one
// goes out only when a later round's samples fill the datagram).
TEST(Interop, ACycloneBurstLeavesWhenWriteAllReturns) {
  int domain = test::fresh_domain(kDomainBase);
  auto fast = Participant::create(test::options(Backend::fastdds, domain, "fast"));
  auto cyclone = Participant::create(test::options(Backend::cyclonedds, domain, "cyclone"));
  Qos q = qos::command();
  q.reliability = Qos::Reliability::best_effort;
  EndpointOptions o;
  o.qos = q;
  auto w = cyclone.writer<msg::FireCommand>("test/burst", o);
  auto r = fast.reader<msg::FireCommand>("test/burst", o);
  ASSERT_TRUE(w.wait_matched(1, 10s));
  ASSERT_TRUE(r.wait_matched(1, 10s));
  std::uint32_t round = 0;
  int whole = 0;
  test::eventually(
      [&] {  // (a first burst may go before the reader has matched the writer: try again)
        ++round;
        std::vector<msg::FireCommand> burst(3);
        for (auto& c : burst) c.tick = round;
        if (w.write_all(burst) != burst.size()) return false;
        int mine = 0;
        const auto end = std::chrono::steady_clock::now() + 500ms;
        while (mine < 3 && std::chrono::steady_clock::now() < end)
          if (auto c = r.take_wait(50ms); c && c->tick == round) ++mine;
        return (whole = mine) == 3;
      },
      10s);
  EXPECT_EQ(whole, 3) << "round " << round;
}

TEST(Interop, TableTopicsWithTheirOwnQos) {
  int domain = test::fresh_domain(kDomainBase);
  auto fast = Participant::create(test::options(Backend::fastdds, domain, "fast"));
  auto cyclone = Participant::create(test::options(Backend::cyclonedds, domain, "cyclone"));
  // transient local: the late Cyclone reader still gets the Fast DDS writer's last state
  EndpointOptions red;
  red.partition = "red";
  auto w = fast.writer<msg::AgentState>(topic::kAgentState, red);
  auto in = test::filled<msg::AgentState>();
  w.write(in);
  auto r = cyclone.reader<msg::AgentState>(topic::kAgentState, red);
  auto out = r.take_wait(10s);
  ASSERT_TRUE(out);
  EXPECT_EQ(*out, in);
  // keyed best-effort telemetry in per-vehicle partitions, Cyclone to a Fast DDS reader of
  // every vehicle (a pattern partition) and back to a Cyclone reader of one vehicle
  auto pw = cyclone.writer<msg::VehiclePose>(topic::kMocapPose);
  ASSERT_TRUE(pw.register_instance(test::filled<msg::VehiclePose>()));
  auto pr = fast.reader<msg::VehiclePose>(topic::kMocapPose);
  ASSERT_TRUE(pw.wait_matched(1, 10s));
  ASSERT_TRUE(pr.wait_matched(1, 10s));
  std::optional<msg::VehiclePose> pose;
  ASSERT_TRUE(test::eventually([&] {
    pw.write(test::filled<msg::VehiclePose>());
    return (pose = pr.take_wait(50ms)).has_value();
  }));
  EXPECT_EQ(*pose, test::filled<msg::VehiclePose>());
  // Fast DDS writing vehicles 1 and 2; the Cyclone reader of vehicle 2 matches one writer
  auto fw = fast.writer<msg::VehiclePose>(topic::kMocapPose);
  msg::VehiclePose one, two;
  one.vehicle_id = 1;
  two.vehicle_id = 2;
  ASSERT_TRUE(fw.register_instance(one) && fw.register_instance(two));
  EndpointOptions own;
  own.instance = instance_of(two);
  auto cr = cyclone.reader<msg::VehiclePose>(topic::kMocapPose, own);
  ASSERT_TRUE(cr.wait_matched(1, 10s));
  std::optional<msg::VehiclePose> got;
  ASSERT_TRUE(test::eventually([&] {
    fw.write(one);
    fw.write(two);
    return (got = cr.take_wait(50ms)).has_value();
  }));
  EXPECT_EQ(got->vehicle_id, 2);
  // Fast DDS's writer of vehicle 2 (and Cyclone's, if its one vehicle is 2); never vehicle 1's
  const int want = 1 + (test::filled<msg::VehiclePose>().vehicle_id == 2 ? 1 : 0);
  EXPECT_TRUE(test::eventually([&] { return cr.matched() == want; }));
  // Once Cyclone has discovered vehicle 1's writer (a reader of every vehicle matches it,
  // with vehicle 2's and Cyclone's own), the filtered reader would have matched it too.
  auto every = cyclone.reader<msg::VehiclePose>(topic::kMocapPose);
  EXPECT_TRUE(every.wait_matched(3, 10s)) << every.matched();
  EXPECT_EQ(cr.matched(), want);
}

// ---- through idlc's generated code ----

template <class T>
const dds_topic_descriptor_t* descriptor();
#define SWARM_GEN(T)                                   \
  template <>                                          \
  const dds_topic_descriptor_t* descriptor<msg::T>() { \
    return &swarm_idl_##T##_desc;                      \
  }
SWARM_GEN(VehiclePose)
SWARM_GEN(Detections)
SWARM_GEN(VelocityCommand)
SWARM_GEN(FireCommand)
SWARM_GEN(AgentState)
SWARM_GEN(Observation)
SWARM_GEN(TeamSignal)
SWARM_GEN(TeamStates)
SWARM_GEN(TransitionMatrix)
SWARM_GEN(MatchStatus)
SWARM_GEN(CombatEvent)
SWARM_GEN(SimClock)
SWARM_GEN(CameraFrame)
SWARM_GEN(ModelChunk)
SWARM_GEN(WorkerStatus)
SWARM_GEN(RolloutOrder)
SWARM_GEN(Trajectory)
#undef SWARM_GEN

// A plain Cyclone program built on the generated C types: takes each sample and writes it back.
class GeneratedEcho {
 public:
  GeneratedEcho(int domain, const dds_topic_descriptor_t* desc, const std::string& in, const std::string& out) {
    pp_ = dds_create_participant(static_cast<dds_domainid_t>(domain), nullptr, nullptr);
    qos_ = dds_create_qos();
    dds_qset_reliability(qos_, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
    dds_qset_history(qos_, DDS_HISTORY_KEEP_ALL, 0);
    dds_data_representation_id_t rep[] = {DDS_DATA_REPRESENTATION_XCDR1};
    dds_qset_data_representation(qos_, 1, rep);
    auto tin = dds_create_topic(pp_, desc, in.c_str(), nullptr, nullptr);
    auto tout = dds_create_topic(pp_, desc, out.c_str(), nullptr, nullptr);
    reader_ = dds_create_reader(pp_, tin, qos_, nullptr);
    writer_ = dds_create_writer(pp_, tout, qos_, nullptr);
  }
  ~GeneratedEcho() {
    dds_delete(pp_);
    dds_delete_qos(qos_);
  }
  bool ok() const { return pp_ > 0 && reader_ > 0 && writer_ > 0; }
  // Echoes what has arrived; returns how many samples it echoed.
  int pump() {
    void* samples[1] = {nullptr};
    dds_sample_info_t info[1];
    int n = 0;
    while (dds_take(reader_, samples, info, 1, 1) > 0) {
      if (info[0].valid_data && dds_write(writer_, samples[0]) == 0) ++n;
      dds_return_loan(reader_, samples, 1);
    }
    dds_write_flush(writer_);  // the domain (ours, joined) batches writes
    return n;
  }

 private:
  dds_entity_t pp_ = 0, reader_ = 0, writer_ = 0;
  dds_qos_t* qos_ = nullptr;
};

TEST(Interop, EveryTypeThroughIdlcGeneratedCode) {
  int domain = test::fresh_domain(kDomainBase);
  auto ours = Participant::create(test::options(Backend::cyclonedds, domain, "ours"));
  test::for_each_type<msg::AllMessages>([&]<class T>() {
    std::string name(msg::type_support<T>().name.substr(11));
    SCOPED_TRACE(name);
    GeneratedEcho echo(domain, descriptor<T>(), "gen/" + name, "gen/" + name + "/back");
    ASSERT_TRUE(echo.ok());
    auto w = ours.writer<T>("gen/" + name, reliable());
    auto r = ours.reader<T>("gen/" + name + "/back", reliable());
    ASSERT_TRUE(w.wait_matched(1, 10s));
    ASSERT_TRUE(r.wait_matched(1, 10s));
    const T in = test::filled<T>(9);
    ASSERT_TRUE(w.write(in));
    std::optional<T> out;
    ASSERT_TRUE(test::eventually([&] {
      echo.pump();
      return (out = r.take()).has_value();
    })) << "the generated code did not echo " << name;
    EXPECT_EQ(*out, in);
  });
}

}  // namespace
}  // namespace swarm::dds
