// One vehicle's tick, the one piece of code that both the DDS agent node and the in-process
// runner (play_match) call, so that both decide on exactly the same numbers. A tick has two
// halves with the network's turn between them:
//   sense():  the perception (own pose, missiles left, this tick's detections, the teammates'
//             reports picked for the tick) and the observation window's step;
//   then, when a decision is due: observation() goes to the command center (or an
//             in-process MatrixServer), whose answer, if any, is serve()d;
//   act():    the AgentCore's decision, action and DWA; at a decision, report() is the
//             AgentState the teammates get.
// Owns the AgentCore, the observation window and pfsm-drl's source of P. Not thread-safe;
// no clock, no DDS (time and inputs are arguments).
#pragma once

#include <memory>

#include "swarm/agent/agent.hpp"
#include "swarm/agent/observation.hpp"
#include "swarm/agent/teammate_reports.hpp"

namespace swarm::agent {

class AgentStep {
 public:
  AgentStep(std::uint16_t id, msg::Team team, int rank, int team_size, AgentConfig config);

  // A vehicle killed this match: its track leaves the observation window.
  void forget(std::uint16_t id) { window_.forget(id); }

  // The first half of the tick at `time_s`. `detections` is null when none came for this
  // tick. Returns decision_due().
  bool sense(const msg::VehiclePose& own, int missiles, const msg::Detections* detections, const TeammateReports& reports,
             std::uint32_t tick, double time_s);
  const Perception& perception() const { return perception_; }
  // Whether act() decides this tick (then the network may serve a P first).
  bool decision_due() const { return core_.decision_due(time_s_); }
  // Whether this agent decides on a served P (pfsm-drl); the others ignore serve().
  bool takes_matrix() const { return external_ != nullptr; }
  // The network's input for the decision due now.
  msg::Observation observation(const sim::Scenario& s) const { return observe(s, core_, perception_, window_, tick_); }
  // The P served for this tick's decision (pfsm-drl); without one it decides on P^t.
  void serve(const Matrix& p);

  // The second half: decide (if due), act, plan the motion.
  AgentOutput act(const sim::Scenario& s) { return core_.tick(s, perception_, time_s_); }
  // What this tick's output tells the teammates (published at a decision: out.decided).
  msg::AgentState report(const AgentOutput& out) const;

  const AgentCore& core() const { return core_; }

 private:
  AgentCore core_;
  std::shared_ptr<ExternalMatrix> external_;  // pfsm-drl only
  ObservationWindow window_;
  Perception perception_;
  msg::VehiclePose own_;
  std::uint32_t tick_ = 0;
  double time_s_ = 0;
};

}  // namespace swarm::agent
