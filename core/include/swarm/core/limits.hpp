// The range of every input value that both a file and a command-line flag can set, in one
// place: the file loaders (yaml::Fields) and the flags (swarm::cli::in_range) check a value
// against the same Range, with the same words, so `team_size: 0` in a manifest and
// `--team-size 0` are refused alike. NaN is in no range.
#pragma once

#include <cstdint>
#include <limits>
#include <string>

#include <fmt/format.h>

namespace swarm {

template <class T>
struct Range {
  T lo, hi;
  constexpr bool contains(T v) const { return v >= lo && v <= hi; }  // false for NaN
};

// "V is out of range [LO, HI]", or for a range open at the top "must be at least LO, got V":
// yaml::Value's words.
template <class T>
std::string out_of_range(T v, Range<T> r) {
  if (r.hi >= std::numeric_limits<int>::max()) return fmt::format("must be at least {}, got {}", r.lo, v);
  return fmt::format("{} is out of range [{}, {}]", v, r.lo, r.hi);
}

namespace limits {
inline constexpr Range<int> kTeamSize{1, 500};                  // vehicles per team
inline constexpr Range<int> kMatches{1, 10'000'000};            // matches, games, matches per episode
inline constexpr Range<int> kEpisodes{1, 10'000'000};           // training episodes
inline constexpr Range<std::int64_t> kSeed{0, std::numeric_limits<std::int64_t>::max()};
inline constexpr Range<int> kMaxSteps{1, 100'000'000};          // a match's time limit in steps
inline constexpr Range<double> kDecisionPeriodS{0.01, 60.0};    // sim seconds between decisions
inline constexpr Range<double> kSpeed{0.01, 1000.0};            // real time: sim seconds per wall second
inline constexpr Range<double> kDurationS{0.0, 1e7};            // a run's limit in seconds (0: none)
inline constexpr Range<int> kThreads{1, 64};                    // worker threads (libtorch, rollouts)
inline constexpr Range<int> kSamples{1, 100'000'000};           // benchmark samples and warm-up rounds
inline constexpr Range<int> kPort{0, 65535};                     // a TCP port (0: any free one)
inline constexpr Range<double> kRateHz{0.01, 10000.0};          // a message rate, per second
inline constexpr Range<int> kQueueMessages{1, 100000};         // a bounded queue's length
inline constexpr Range<int> kWorkers{1, 1000};                  // rollout workers of a learner
inline constexpr Range<int> kLearners{1, 64};                   // data-parallel learner processes
inline constexpr Range<double> kHeartbeatS{0.05, 10.0};         // a rollout worker's heartbeat period
inline constexpr Range<double> kWorkerTimeoutS{0.2, 3600.0};    // silence after which a worker is dead
inline constexpr Range<double> kAgeS{0.0, 3600.0};              // an age limit or a fade in sim seconds (pose fusion)
inline constexpr Range<double> kWaitMs{0.0, 60000.0};           // a wait in milliseconds (0: none)
inline constexpr Range<double> kPeriodS{0.01, 3600.0};          // seconds between periodic checks or reports
inline constexpr Range<int> kCount{0, 1'000'000'000};           // messages or frames to take or send (0: no limit)
inline constexpr Range<int> kDomainId{0, 230};                  // DDS domain (dds::kMaxDomainId: the RTPS port mapping)
}  // namespace limits

}  // namespace swarm
