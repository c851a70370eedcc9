#include "swarm/security/access.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "swarm/dds/topics.hpp"

namespace swarm::security {
namespace {

namespace t = dds::topic;
std::string s(std::string_view v) { return std::string(v); }

// A rule for the default partition has no <partitions> element (the specification's
// reading of "no partitions"); named partitions get a second rule that lists them.
std::string rule_xml(const char* tag, const Rule& r) {
  std::string topics = "          <topics>\n";
  for (const auto& topic : r.topics) topics += fmt::format("            <topic>{}</topic>\n", topic);
  topics += "          </topics>\n";
  std::string out, named;
  for (const auto& p : r.partitions) {
    if (p.empty()) {
      out += fmt::format("        <{}>\n{}        </{}>\n", tag, topics, tag);
    } else {
      named += fmt::format("            <partition>{}</partition>\n", p);
    }
  }
  if (!named.empty())
    out += fmt::format("        <{}>\n{}          <partitions>\n{}          </partitions>\n        </{}>\n", tag, topics,
                       named, tag);
  return out;
}

}  // namespace

std::vector<Participant> participants(const launch::Fleet& f, int team_size) {
  const std::vector<std::string> world{s(t::kCameraImage), s(t::kMatchStatus), s(t::kCombatEvent), s(t::kSimClock)};
  // Per-instance topics (poses, detections): each vehicle's travel in a partition of its
  // own, "vehicle/<id>" (TopicInfo::instance_partition); a reader of all joins "vehicle/*".
  const std::string vehicles = std::string(dds::find_topic(t::kMocapPose)->instance_partition) + "*";
  const std::vector<std::string> per_vehicle{s(t::kMocapPose), s(t::kDetections)};
  const std::vector<std::string> commands{s(t::kVelocityCmd), s(t::kFireCmd)};
  std::vector<Participant> out;
  for (const auto& h : f.hosts)
    for (const auto& p : h.processes) {
      if (p.kind == launch::FleetProcess::Kind::bridge) {
        out.push_back({"bridge", "", {{world, {""}}, {per_vehicle, {vehicles}}},
                       {{commands, {"", f.red_partition, f.blue_partition}}}});
      } else if (p.kind == launch::FleetProcess::Kind::record) {
        out.push_back({"record", "", {}, {{{"*"}, {"", f.red_partition, f.blue_partition, vehicles}}}});
      } else if (p.kind == launch::FleetProcess::Kind::view) {
        // the live view: reads every topic, as the recorder does, and may write none
        out.push_back({"view", "", {}, {{{"*"}, {"", f.red_partition, f.blue_partition, vehicles}}}});
      } else if (p.kind == launch::FleetProcess::Kind::monitor) {
        out.push_back({"monitor", "", {}, {{{s(t::kAgentState)}, {f.red_partition, f.blue_partition}}}});
      } else if (p.kind == launch::FleetProcess::Kind::center) {
        continue;  // both teams' centers get their folder below, placed in the fleet or not
      } else if (p.kind == launch::FleetProcess::Kind::perception && p.vehicle > 0) {
        // an onboard camera's: writes its own vehicle's camera pose only, reads the frames
        out.push_back({fmt::format("perception-{}", p.vehicle), "",
                       {{{s(t::kPerceptionPose)}, {std::string(dds::find_topic(t::kMocapPose)->instance_partition) +
                                                    std::to_string(p.vehicle)}}},
                       {{{s(t::kCameraImage)}, {""}}}});
      } else if (p.kind == launch::FleetProcess::Kind::perception) {
        // writes the camera poses of every vehicle (each in its own partition), reads the frames
        out.push_back({"perception", "", {{{s(t::kPerceptionPose)}, {vehicles}}}, {{{s(t::kCameraImage)}, {""}}}});
      } else if (p.kind == launch::FleetProcess::Kind::rollout) {
        // a rollout worker (one identity for all of them): reads the model and its orders,
        // writes heartbeats and trajectories
        if (std::none_of(out.begin(), out.end(), [](const Participant& x) { return x.name == "rollout"; }))
          out.push_back({"rollout", "", {{{s(t::kTrainWorker), s(t::kTrainTrajectory)}, {""}}},
                         {{{s(t::kTrainModel), s(t::kTrainOrder)}, {""}}}});
      } else if (p.kind == launch::FleetProcess::Kind::train && p.rank == 0) {
        // the lead learner (the other ranks talk c10d, not DDS): the model and the orders out,
        // heartbeats and trajectories in
        out.push_back({"train", "", {{{s(t::kTrainModel), s(t::kTrainOrder)}, {""}}},
                       {{{s(t::kTrainWorker), s(t::kTrainTrajectory)}, {""}}}});
      } else if (p.kind == launch::FleetProcess::Kind::agent) {
        bool red = p.id <= team_size;
        const auto& part = red ? f.red_partition : f.blue_partition;
        auto own = per_vehicle;  // its own vehicle's pose (mocap, camera) and detections only
        own.push_back(s(t::kPerceptionPose));
        out.push_back({fmt::format("agent-{}", p.id), red ? "red" : "blue",
                       {{{s(t::kVelocityCmd), s(t::kFireCmd), s(t::kAgentState), s(t::kObservation), s(t::kTeamSignal)}, {part}}},
                       {{world, {""}},
                        {own, {std::string(dds::find_topic(t::kMocapPose)->instance_partition) + std::to_string(p.id)}},
                        {{s(t::kAgentState), s(t::kTransition), s(t::kTeamSignal)}, {part}}}});
      }
    }
  for (const auto* team : {"red", "blue"}) {
    const auto& part = std::string(team) == "red" ? f.red_partition : f.blue_partition;
    out.push_back({fmt::format("center-{}", team), team, {{{s(t::kTransition)}, {part}}},
                   {{{s(t::kObservation), s(t::kAgentState)}, {part}}, {{s(t::kMatchStatus)}, {""}}}});
  }
  return out;
}

std::string subject_name(const std::string& participant) { return fmt::format("CN={},O=swarm", participant); }

std::string governance_xml(int domain_id, const Protection& protect) {
  // Unauthenticated participants are refused; discovery, liveliness, metadata and whole
  // messages are protected as `protect` says; every topic's reads and writes are
  // access-controlled and payloads encrypted.
  const bool discovery = protect.discovery != "NONE";
  return fmt::format(R"(<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains>
        <id>{0}</id>
      </domains>
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>{1}</discovery_protection_kind>
      <liveliness_protection_kind>{1}</liveliness_protection_kind>
      <rtps_protection_kind>{3}</rtps_protection_kind>
      <topic_access_rules>
        <topic_rule>
          <topic_expression>*</topic_expression>
          <enable_discovery_protection>{4}</enable_discovery_protection>
          <enable_liveliness_protection>{4}</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>{2}</metadata_protection_kind>
          <data_protection_kind>ENCRYPT</data_protection_kind>
        </topic_rule>
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
)",
                     domain_id, protect.discovery, protect.metadata, protect.rtps, discovery ? "true" : "false");
}

std::string permissions_xml(const Participant& p, int domain_id, const std::string& not_before,
                            const std::string& not_after) {
  std::string rules;
  for (const auto& r : p.publish) rules += rule_xml("publish", r);
  for (const auto& r : p.subscribe) rules += rule_xml("subscribe", r);
  return fmt::format(R"(<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="{}">
      <subject_name>{}</subject_name>
      <validity>
        <not_before>{}</not_before>
        <not_after>{}</not_after>
      </validity>
      <allow_rule>
        <domains>
          <id>{}</id>
        </domains>
{}      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
)",
                     p.name, subject_name(p.name), not_before, not_after, domain_id, rules);
}

}  // namespace swarm::security
