// "cautious": a transition-matrix policy of one's own. Each state gets a desirability from the
// condition features (fight while armed and not outnumbered, run from threats when low on
// missiles, answer calls for help), the current state a bonus (hysteresis: no jitter), and
// each row of P is a softmax over the successors the mask allows.
#include <cmath>

#include <swarm/agent/plugin_abi.hpp>

namespace {

using swarm::plugin::DecisionInput;
using swarm::plugin::kStates;

enum { kSearch, kTrack, kEscape, kCooperate, kSupport };

class Cautious final : public swarm::plugin::TransitionPolicy {
 public:
  bool matrix(const DecisionInput& in, double (&p)[kStates][kStates]) override {
    const float visible = in.features[0], shot_ready = in.features[2], threats = in.features[3],
                missiles = in.features[4], outnumbered = in.features[6], help = in.features[7];
    const bool armed = missiles > 0;
    double want[kStates];
    want[kSearch] = visible == 0 && help == 0 ? 2.0 : 0.0;
    want[kTrack] = visible > 0 && armed ? 2.0 + shot_ready - 2.0 * threats * (1.0 - missiles) : -1.0;
    want[kEscape] = threats > 0 ? (missiles < 0.34 || outnumbered > 0 ? 3.5 : 1.0) : (!armed && visible > 0 ? 2.0 : -1.0);
    want[kCooperate] = outnumbered > 0 ? 2.5 : -1.0;
    want[kSupport] = help > 0 && visible == 0 ? 2.5 : -1.0;
    for (int from = 0; from < kStates; ++from) {
      double sum = 0;
      for (int to = 0; to < kStates; ++to) {
        p[from][to] = in.allowed[from][to] ? std::exp((want[to] + (from == to ? 1.5 : 0.0)) / 0.5) : 0.0;
        sum += p[from][to];
      }
      for (int to = 0; to < kStates; ++to) p[from][to] /= sum;
    }
    return true;
  }
};

}  // namespace

SWARM_DECIDER_PLUGIN(Cautious)
