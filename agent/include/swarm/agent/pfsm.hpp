// The probabilistic finite state machine of the paper: states, the allowed-transition mask,
// transition matrices P and the PFSM step s' = argmax over allowed s' of P(s, s').
// Pure and allocation-free. States are swarm::msg::PfsmState (Search, Track, Escape,
// Cooperate, Support, numbered 0-4 here, 1-5 in the paper's plots).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <string_view>

#include "swarm/msg/common.hpp"

namespace swarm::agent {

using State = msg::PfsmState;
inline constexpr int kStates = 5;
inline constexpr std::array<State, kStates> kAllStates{State::search, State::track, State::escape,
                                                       State::cooperate, State::support};
constexpr int index(State s) { return static_cast<int>(s); }
std::string_view name(State s);  // "search", "track", ...

// P(from, to), row-major; rows sum to 1.
using Matrix = std::array<float, kStates * kStates>;
inline float& at(Matrix& p, State from, State to) { return p[index(from) * kStates + index(to)]; }
inline float at(const Matrix& p, State from, State to) { return p[index(from) * kStates + index(to)]; }

// The allowed-transition mask (docs/pfsm.md draws it). Staying is always allowed. Not
// allowed: asking for help out of a calm search (Search -> Cooperate: escape first), and
// leaving a fight or a flight to support someone else (Track/Escape/Cooperate -> Support),
// and Support -> Cooperate (a supporter asks for help by escaping first).
bool allowed(State from, State to);

// Why P cannot be obeyed ("" if it can): every entry finite and in [0, 1], each row summing
// to 1 within 1e-3, no mass on a transition the mask forbids (within 1e-3).
std::string check_matrix(const Matrix& p);

// The PFSM step: the allowed successor with the largest P(s, .); ties go to staying, then
// to the lower state number. `p` must have passed check_matrix().
State pfsm_step(const Matrix& p, State current);

}  // namespace swarm::agent
