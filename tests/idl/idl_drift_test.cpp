// The plain C++ structs are written by hand; these tests fail the moment they drift from
// idl/msg/*.idl: (1) the IDL they describe, field for field, equals the files' IDL;
// (2) fastddsgen's generated code decodes our bytes and re-encodes exactly the same bytes.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>

#include "support/fill.hpp"
#include "swarm/msg/cdr.hpp"
#include "swarm/msg/messages.hpp"
#include "swarm/msg/type_support.hpp"

#ifdef SWARM_HAVE_FASTDDS_GEN
#include "fastdds/AgentPubSubTypes.h"
#include "fastdds/CameraPubSubTypes.h"
#include "fastdds/CommandPubSubTypes.h"
#include "fastdds/SensingPubSubTypes.h"
#include "fastdds/TrainingPubSubTypes.h"
#include "fastdds/WorldPubSubTypes.h"
#endif

namespace swarm::msg {
namespace {

// Canonical form of the struct and enum definitions in an IDL text: name -> "member;member;..."
std::map<std::string, std::string> parse_idl(std::string text) {
  text = std::regex_replace(text, std::regex(R"(//[^\n]*)"), "");
  text = std::regex_replace(text, std::regex(R"(/\*[\s\S]*?\*/)"), "");
  text = std::regex_replace(text, std::regex(R"((^|\n)\s*#[^\n]*)"), "\n");
  text = std::regex_replace(text, std::regex(R"(\s+)"), " ");
  text = std::regex_replace(text, std::regex(R"(\s*([<>,;{}\[\]])\s*)"), "$1");
  std::map<std::string, std::string> defs;
  std::regex def(R"((@final )?(struct|enum) (\w+)\{([^{}]*)\};)");
  for (std::sregex_iterator it(text.begin(), text.end(), def), end; it != end; ++it) {
    std::string body = (*it)[4];
    defs[std::string((*it)[2]) + " " + std::string((*it)[3])] =
        std::string((*it)[1]) + body;
  }
  return defs;
}

std::map<std::string, std::string> idl_files() {
  std::map<std::string, std::string> all;
  for (const auto& e : std::filesystem::directory_iterator(SWARM_SOURCE_DIR "/idl/msg")) {
    if (e.path().extension() != ".idl") continue;
    std::ifstream in(e.path());
    std::stringstream ss;
    ss << in.rdbuf();
    for (auto& [k, v] : parse_idl(ss.str())) all[k] = v;
  }
  return all;
}

TEST(IdlDrift, StructsDescribeExactlyTheIdlFiles) {
  const auto files = idl_files();
  ASSERT_GT(files.size(), 10u);
  std::set<std::string> mirrored;
  for (const auto* t : all_types()) {
    for (const auto& [name, body] : parse_idl(t->idl())) {
      SCOPED_TRACE(std::string(t->name) + " uses " + name);
      auto it = files.find(name);
      ASSERT_NE(it, files.end()) << name << " is not in idl/msg/*.idl";
      EXPECT_EQ(body, it->second) << "C++ mirror:\n" << t->idl();
      mirrored.insert(name);
    }
  }
  for (const auto& [name, body] : files)
    EXPECT_TRUE(mirrored.count(name)) << name << " is in the IDL but no message uses it";
}

TEST(IdlDrift, EmittedIdlIsSelfContained) {
  auto idl = type_support<Observation>().idl();
  EXPECT_NE(idl.find("module swarm_idl {"), std::string::npos);
  EXPECT_LT(idl.find("struct Motion2D"), idl.find("struct ObservationStep"));
  EXPECT_LT(idl.find("struct TrackWindow"), idl.find("struct Observation {"));
  EXPECT_NE(idl.find("enum PfsmState { STATE_SEARCH,"), std::string::npos);
}

#ifdef SWARM_HAVE_FASTDDS_GEN
template <class Ours, class Generated, class PubSub>
void same_bytes_through_fastddsgen_code() {
  SCOPED_TRACE(std::string(Ours::idl_name));
  auto in = test::filled<Ours>();
  std::vector<std::uint8_t> ours;
  ASSERT_EQ(cdr::encode(in, ours), "");
  PubSub pubsub;
  EXPECT_EQ(std::string(pubsub.getName()), std::string(Ours::idl_name));
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(ours.size()));
  std::memcpy(payload.data, ours.data(), ours.size());
  payload.length = static_cast<std::uint32_t>(ours.size());
  Generated gen;
  ASSERT_TRUE(pubsub.deserialize(&payload, &gen));
  eprosima::fastrtps::rtps::SerializedPayload_t again(pubsub.m_typeSize);
  ASSERT_TRUE(pubsub.serialize(&gen, &again));
  ASSERT_GE(again.length, ours.size());
  EXPECT_EQ(std::vector<std::uint8_t>(again.data, again.data + ours.size()), ours);
  for (auto i = ours.size(); i < again.length; ++i) EXPECT_EQ(again.data[i], 0) << "padding";
}

TEST(IdlDrift, FastddsgenCodeReencodesOurBytesExactly) {
  same_bytes_through_fastddsgen_code<VehiclePose, swarm_idl::VehiclePose, swarm_idl::VehiclePosePubSubType>();
  same_bytes_through_fastddsgen_code<Detections, swarm_idl::Detections, swarm_idl::DetectionsPubSubType>();
  same_bytes_through_fastddsgen_code<VelocityCommand, swarm_idl::VelocityCommand, swarm_idl::VelocityCommandPubSubType>();
  same_bytes_through_fastddsgen_code<FireCommand, swarm_idl::FireCommand, swarm_idl::FireCommandPubSubType>();
  same_bytes_through_fastddsgen_code<AgentState, swarm_idl::AgentState, swarm_idl::AgentStatePubSubType>();
  same_bytes_through_fastddsgen_code<Observation, swarm_idl::Observation, swarm_idl::ObservationPubSubType>();
  same_bytes_through_fastddsgen_code<TeamSignal, swarm_idl::TeamSignal, swarm_idl::TeamSignalPubSubType>();
  same_bytes_through_fastddsgen_code<TeamStates, swarm_idl::TeamStates, swarm_idl::TeamStatesPubSubType>();
  same_bytes_through_fastddsgen_code<TransitionMatrix, swarm_idl::TransitionMatrix, swarm_idl::TransitionMatrixPubSubType>();
  same_bytes_through_fastddsgen_code<MatchStatus, swarm_idl::MatchStatus, swarm_idl::MatchStatusPubSubType>();
  same_bytes_through_fastddsgen_code<CombatEvent, swarm_idl::CombatEvent, swarm_idl::CombatEventPubSubType>();
  same_bytes_through_fastddsgen_code<SimClock, swarm_idl::SimClock, swarm_idl::SimClockPubSubType>();
  same_bytes_through_fastddsgen_code<CameraFrame, swarm_idl::CameraFrame, swarm_idl::CameraFramePubSubType>();
  same_bytes_through_fastddsgen_code<ModelChunk, swarm_idl::ModelChunk, swarm_idl::ModelChunkPubSubType>();
  same_bytes_through_fastddsgen_code<WorkerStatus, swarm_idl::WorkerStatus, swarm_idl::WorkerStatusPubSubType>();
  same_bytes_through_fastddsgen_code<RolloutOrder, swarm_idl::RolloutOrder, swarm_idl::RolloutOrderPubSubType>();
  same_bytes_through_fastddsgen_code<Trajectory, swarm_idl::Trajectory, swarm_idl::TrajectoryPubSubType>();
}
#endif

}  // namespace
}  // namespace swarm::msg
