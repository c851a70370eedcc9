// The agent node (`swarm agent`): one vehicle's decision making as its own DDS participant.
// It answers every tick of the bridge's clock with the AgentStep that play_match also runs:
// pose (mocap while fresh, the camera pose when mocap goes stale), detections, teammates'
// states, the referee's combat events and (pfsm-drl) its transition matrix in; velocity and
// fire commands, its state at each decision, observations and help signals out, all in its
// team's partition. Lockstep: each tick waits (bounded, 300 ms each) for the referee's events
// before it, the tick's sensors, the teammates' reports of the last decision and P; in real
// time it waits only briefly. An agent that (re)starts mid-match restores its shots and kills
// from the referee's recent events. Prints one `figures ...` line per match and one
// `published agent-N ...` line at the end on stdout (swarm launch reads them).
// The DDS callbacks (vendor threads) only fill the inbox; run() is the one deciding thread.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>

#include "swarm/agent/agent.hpp"
#include "swarm/agent/pose_fusion.hpp"
#include "swarm/dds/participant.hpp"
#include "swarm/msg/world.hpp"
#include "swarm/sim/scenario.hpp"

namespace swarm::agent {

struct AgentNodeOptions {
  int id = 0;                   // the vehicle (1..N: red first, then blue), one of the team's
  msg::Team team = msg::Team::red;
  AgentConfig config;           // decider, decision period, pfsm-rl's policy
  std::string partition;        // of the team's topics (empty: the team's name)
  double matrix_wait_ms = 50;   // pfsm-drl in real time: a decision's wait for P (lockstep: 300)
  double center_wait_s = 0;     // pfsm-drl: how long start-up waits for the command center
  PoseFusionConfig fusion;
  // Teammates' states from the team relay's batches (`swarm relay`, TeamStates) instead of
  // from each teammate (swarm/agent/team_relay.hpp): for large teams on one host.
  bool team_relay = false;
  // 0, or: with no clock writer matched this many seconds after start while the bridge's
  // participant is known, or (after start-up's 10 s) a teammate's state writer unmatched while
  // every teammate's participant is known, run() gives up (returns false) so that the caller
  // makes its participant again (a new GUID: discovery and DDS Security's key exchange anew).
  // For Fast DDS 2.9 with security, whose secure discovery now and then leaves a participant
  // without another's endpoints for good (docs/lan.md). (With team_relay, which is for one
  // host without security, only the clock rule applies.)
  double remake_without_clock_s = 0;
};

// The QoS of a reader of agent states (an agent's, the team relay's): the topic's, keeping a
// few states per agent, so that the one of the last decision is not replaced by a newer one
// before the callback has seen it (keep-last 1 would do that).
dds::Qos teammate_state_qos();

// Throws swarm::Error (naming --id) when the id is not one of the team's in the scenario.
void check_id(const sim::Scenario& s, const AgentNodeOptions& o);

class AgentNode {
 public:
  // Creates the readers and writers on `p` (which must outlive the node); throws as
  // check_id() does.
  AgentNode(dds::Participant& p, sim::Scenario s, AgentNodeOptions o);
  ~AgentNode();
  // Finds the teammates (and the command center, see center_wait_s), then answers the
  // clock until `stop` is set or `duration_s` wall seconds have passed (0: no limit).
  // Returns false only when it gave up for remake_without_clock_s.
  bool run(const std::atomic<bool>& stop, double duration_s = 0);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace swarm::agent
