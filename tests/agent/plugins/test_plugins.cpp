// Decider plugins for plugin_test.cpp, one shared library per PLUGIN_KIND:
//   1 "stay":    P = identity (always stay): a valid matrix the agent must obey
//   2 "invalid": puts mass on a transition the mask forbids (rejected, P^t instead)
//   3 "v99":     built for another interface version (refused at load)
//   4 "decline": returns false (P^t for that decision)
#include <swarm/agent/plugin_abi.hpp>

namespace {

class Test final : public swarm::plugin::TransitionPolicy {
 public:
  bool matrix(const swarm::plugin::DecisionInput& in, double (&p)[swarm::plugin::kStates][swarm::plugin::kStates]) override {
    for (int i = 0; i < swarm::plugin::kStates; ++i)
      for (int j = 0; j < swarm::plugin::kStates; ++j) p[i][j] = i == j ? 1.0 : 0.0;
    if (PLUGIN_KIND == 2) {
      for (int i = 0; i < swarm::plugin::kStates; ++i)
        for (int j = 0; j < swarm::plugin::kStates; ++j)
          if (!in.allowed[i][j]) p[i][i] = 0, p[i][j] = 1.0;  // all of a row on a forbidden move
    }
    return PLUGIN_KIND != 4;
  }
};

}  // namespace

#if PLUGIN_KIND == 3
extern "C" __attribute__((visibility("default"))) std::uint32_t swarm_decider_abi_version() { return 99; }
#else
SWARM_DECIDER_PLUGIN(Test)
#endif
