// A decider of one's own: a transition-matrix policy compiled as a shared library and run by
//   swarm agent --decider plugin:PATH       (one vehicle, on DDS)
//   swarm play --red plugin:PATH ...        (matches in process; swarm eval alike)
// This header is the whole interface, and stands alone (no other swarm header, no library to
// link): a plugin includes it, derives from TransitionPolicy and names its class once with
// SWARM_DECIDER_PLUGIN. examples/plugin_decider/ is one.
//
// At every decision the agent asks the plugin for the PFSM's transition matrix P and steps
// as for PFSM-DRL and PFSM-RL: the next state is the allowed successor with the largest
// P(current, .). A P that is not a stochastic matrix respecting the mask (entries finite in
// [0, 1], rows summing to 1, no mass where `allowed` is false) is rejected, counted, and
// replaced by the rule template P^t, as is a decision where matrix() returns false.
//
// Versioning: kDeciderAbiVersion changes whenever anything in this file does; the loader
// refuses a plugin built for another version, naming both.
#pragma once

#include <cstdint>

namespace swarm::plugin {

inline constexpr std::uint32_t kDeciderAbiVersion = 1;
inline constexpr int kStates = 5;    // 0 Search, 1 Track, 2 Escape, 3 Cooperate, 4 Support
inline constexpr int kFeatures = 8;  // the condition features, in this order:

// features[0] visible enemies / 5 (at most 1)
//         [1] distance to the nearest visible enemy / detection radius (1.5: none)
//         [2] 1 if an enemy is inside my attack sector and range, else 0
//         [3] enemies that have me in their sector and range / 3 (at most 1)
//         [4] missiles left / missiles at the start
//         [5] teammates within detection range / 5 (at most 1)
//         [6] 1 if outnumbered (more enemies in view than allies near, me included)
//         [7] 1 if a teammate asked for help and nobody nearer is closer to it
struct DecisionInput {
  float features[kFeatures];
  int current_state;                 // 0..4
  bool allowed[kStates][kStates];    // the PFSM's transition mask: allowed[from][to]
};

// One instance per vehicle that uses the plugin (created when its agent starts, destroyed
// when it stops); calls to one instance come from one thread.
class TransitionPolicy {
 public:
  virtual ~TransitionPolicy() = default;
  // Fill p[from][to]; return false to let this decision fall back to P^t.
  virtual bool matrix(const DecisionInput& in, double (&p)[kStates][kStates]) = 0;
};

}  // namespace swarm::plugin

// The three symbols the loader looks up (SWARM_DECIDER_PLUGIN defines them).
extern "C" {
std::uint32_t swarm_decider_abi_version();
swarm::plugin::TransitionPolicy* swarm_decider_create();
void swarm_decider_destroy(swarm::plugin::TransitionPolicy* policy);
}

#define SWARM_DECIDER_PLUGIN(Class)                                                                   \
  extern "C" __attribute__((visibility("default"))) std::uint32_t swarm_decider_abi_version() {      \
    return swarm::plugin::kDeciderAbiVersion;                                                         \
  }                                                                                                   \
  extern "C" __attribute__((visibility("default"))) swarm::plugin::TransitionPolicy* swarm_decider_create() { \
    return new Class();                                                                               \
  }                                                                                                   \
  extern "C" __attribute__((visibility("default"))) void swarm_decider_destroy(                       \
      swarm::plugin::TransitionPolicy* policy) {                                                      \
    delete policy;                                                                                    \
  }
