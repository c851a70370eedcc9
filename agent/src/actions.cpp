#include "swarm/agent/actions.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "swarm/sim/geometry.hpp"

namespace swarm::agent {
namespace {

using sim::Vec2;

const Contact* find(const std::vector<Contact>& v, std::uint16_t id) {
  for (const auto& c : v)
    if (c.id == id) return &c;
  return nullptr;
}

bool clear_spot(const sim::Scenario& s, Vec2 q, double margin) {
  double r = s.vehicle_radius_m + margin;
  if (q.x < r || q.y < r || q.x > s.width_m - r || q.y > s.height_m - r) return false;
  for (const auto& o : s.obstacles)
    if (o.overlaps_disc(q, r)) return false;
  return true;
}

bool sight_blocked(const sim::Scenario& s, Vec2 a, Vec2 b) {
  for (const auto& o : s.obstacles)
    if (o.blocks_segment(a, b)) return true;
  return false;
}

const sim::TeamSpec& spec_of(const sim::Scenario& s, msg::Team team) { return team == msg::Team::red ? s.red : s.blue; }

// A point `standoff` short of `target` on the line from `me`: close enough to fire.
Vec2 approach(Vec2 me, Vec2 target, double standoff) {
  Vec2 d = target - me;
  double n = sim::norm(d);
  return n <= standoff ? me + d * 0.2 : target - d * (standoff / n);
}

// The contact nearest to `from`, the first of equals; nullptr when there is none.
const Contact* nearest(const std::vector<Contact>& v, Vec2 from) {
  const Contact* best = nullptr;
  for (const auto& c : v)
    if (!best || sim::norm(c.p - from) < sim::norm(best->p - from)) best = &c;
  return best;
}

// An enemy a teammate sees comes first: the searcher heads for the nearest one (the team's
// eyes are shared, so a lone survivor seen by anyone is hunted by everyone searching); else
// the search map's next cell.
Vec2 search_goal(const sim::Scenario& s, const Perception& p, SearchMap& map) {
  const Contact* hunt = nearest(p.known, p.p);
  if (hunt) return approach(p.p, hunt->p + hunt->v * 0.3, 0.7 * s.attack_radius_m);
  return map.goal(s, p);
}

Vec2 escape_goal(const sim::Scenario& s, const Perception& p) {
  std::vector<Vec2> enemies;
  for (const auto& o : p.seen)
    if (o.team != p.team) enemies.push_back(o.p);
  if (enemies.empty()) return p.p;
  Vec2 best = p.p;
  double best_score = -INFINITY;
  constexpr int kSamples = 16;
  const auto frame = sim::team_frame(s, spec_of(s, p.team));  // the samples in the team's frame
  for (double radius : {1.5, 3.0}) {
    for (int i = 0; i < kSamples; ++i) {
      double a = 2 * std::numbers::pi * i / kSamples;
      Vec2 q = p.p + frame.direction({std::cos(a), std::sin(a)}) * radius;
      if (!clear_spot(s, q, 0.2)) continue;
      double score = INFINITY;
      bool covered = true;
      for (auto e : enemies) {
        score = std::min(score, sim::norm(q - e));
        covered = covered && sight_blocked(s, e, q);
      }
      if (covered) score += s.detection_radius_m;  // cover behind an obstacle beats distance
      if (score > best_score) {
        best_score = score;
        best = q;
      }
    }
  }
  return best;
}

}  // namespace

void SearchMap::layout(const sim::Scenario& s, msg::Team team) {
  nx_ = std::max(1, static_cast<int>(std::ceil(s.width_m / s.detection_radius_m)));
  ny_ = std::max(1, static_cast<int>(std::ceil(s.height_m / s.detection_radius_m)));
  const auto n = static_cast<std::size_t>(nx_ * ny_);
  mass_.assign(n, 0.0);
  open_.assign(n, false);
  const auto& enemy = spec_of(s, team == msg::Team::red ? msg::Team::blue : msg::Team::red);
  bool any = false;
  for (std::size_t c = 0; c < n; ++c) {
    Vec2 q = centre(s, static_cast<int>(c));
    open_[c] = clear_spot(s, q, 0.3);
    if (open_[c] && enemy.starts_at(q)) mass_[c] = 1, any = true;
  }
  if (!any)
    for (const auto& b : enemy.start) mass_[static_cast<std::size_t>(cell(s, (b.box.min + b.box.max) * 0.5))] = 1;
  target_ = -1;
}

int SearchMap::cell(const sim::Scenario& s, Vec2 q) const {
  int i = std::clamp(static_cast<int>(q.x / s.width_m * nx_), 0, nx_ - 1);
  int j = std::clamp(static_cast<int>(q.y / s.height_m * ny_), 0, ny_ - 1);
  return j * nx_ + i;
}

Vec2 SearchMap::centre(const sim::Scenario& s, int c) const {
  return {s.width_m * (c % nx_ + 0.5) / nx_, s.height_m * (c / nx_ + 0.5) / ny_};
}

void SearchMap::spread(const sim::Scenario& s, const Perception& p, double time_s) {
  if (mass_.empty()) layout(s, p.team), now_ = time_s;
  carried_s_ += time_s - now_;
  now_ = time_s;
  // One diffusion step per cell crossing time's tenth: a share moves to each open neighbour;
  // the sums are ordered (left + right) + (down + up), the same in a mirrored arena.
  const double step_s = 0.1 * std::min(s.width_m / nx_, s.height_m / ny_) / s.max_speed_mps;
  std::vector<double> next(mass_.size());
  for (; carried_s_ >= step_s; carried_s_ -= step_s) {
    auto at = [&](int i, int j, double self) {
      if (i < 0 || j < 0 || i >= nx_ || j >= ny_ || !open_[static_cast<std::size_t>(j * nx_ + i)]) return self;
      return mass_[static_cast<std::size_t>(j * nx_ + i)];
    };
    for (int j = 0; j < ny_; ++j)
      for (int i = 0; i < nx_; ++i) {
        const auto c = static_cast<std::size_t>(j * nx_ + i);
        if (!open_[c]) continue;
        const double m = mass_[c];
        next[c] = 0.9 * m + 0.025 * ((at(i - 1, j, m) + at(i + 1, j, m)) + (at(i, j - 1, m) + at(i, j + 1, m)));
      }
    mass_.swap(next);
  }
}

void SearchMap::see(const sim::Scenario& s, Vec2 where) {
  if (mass_.empty()) return;
  const double r = s.detection_radius_m;
  for (std::size_t c = 0; c < mass_.size(); ++c)
    if (sim::norm2(centre(s, static_cast<int>(c)) - where) <= r * r) mass_[c] = 0;
}

void SearchMap::sighted(const sim::Scenario& s, Vec2 where) {
  if (mass_.empty()) return;
  auto& m = mass_[static_cast<std::size_t>(cell(s, where))];
  m = std::max(m, 1.0);
}

double SearchMap::weight(const sim::Scenario& s, Vec2 q) const { return mass_.empty() ? 0 : mass_[static_cast<std::size_t>(cell(s, q))]; }

Vec2 SearchMap::goal(const sim::Scenario& s, const Perception& p) {
  if (mass_.empty()) layout(s, p.team);
  double total = 0;
  for (std::size_t c = 0; c < mass_.size(); ++c) total += open_[c] ? mass_[c] : 0;
  if (total <= 1e-9)  // looked everywhere: anywhere not seen now
    for (std::size_t c = 0; c < mass_.size(); ++c) mass_[c] = open_[c] ? 1 : 0;
  const auto frame = sim::team_frame(s, spec_of(s, p.team));
  auto worth = [&](int c) {
    Vec2 q = centre(s, c);
    double d = sim::norm(q - p.p), w = mass_[static_cast<std::size_t>(c)] / (1 + d / kNearM);
    for (const auto& t : p.teammates)
      if (t.id != p.id && sim::norm(q - t.p) < d) {
        w *= kShared;
        break;
      }
    return w;
  };
  // Cells in the team's frame order, so ties break the same way for either side.
  int best = -1;
  double best_w = 0;
  for (int jf = 0; jf < ny_; ++jf)
    for (int ifr = 0; ifr < nx_; ++ifr) {
      const int c = frame.turned ? (ny_ - 1 - jf) * nx_ + (nx_ - 1 - ifr) : jf * nx_ + ifr;
      if (!open_[static_cast<std::size_t>(c)]) continue;
      double w = worth(c);
      if (best < 0 || w > best_w) best_w = w, best = c;
    }
  if (best < 0) return p.p;
  const bool keep = target_ >= 0 && mass_[static_cast<std::size_t>(target_)] > 0 && worth(target_) >= kKeep * best_w;
  if (!keep) target_ = best;
  return centre(s, target_);
}

Action act(const sim::Scenario& s, State state, const Perception& p, const Conditions& c, ActionMemory& memory) {
  Action a;
  a.goal = p.p;
  if (c.shot_ready && c.missiles > 0 && (state == State::track || state == State::support || state == State::cooperate))
    a.fire_at = c.shot_target;
  const double standoff = 0.7 * s.attack_radius_m;
  switch (state) {
    case State::search:
      a.goal = search_goal(s, p, memory.map);
      break;
    case State::track: {
      // It faces its target, or, holding, the nearest enemy a teammate reports: a vehicle
      // turns only by moving, and one that must turn first fires second.
      const Contact* t = find(p.seen, c.shot_ready ? c.shot_target : c.nearest_enemy);
      a.goal = t ? approach(p.p, t->p + t->v * 0.3, standoff) : p.p;
      if (!t) t = nearest(p.known, p.p);
      if (t) a.face = t->p;
      break;
    }
    case State::escape:
      a.goal = escape_goal(s, p);
      break;
    case State::cooperate: {
      std::uint16_t threat = c.main_threat ? c.main_threat : c.nearest_enemy;
      a.ask_for_help = HelpRequest{p.id, threat, p.p};
      const Contact* nearest = nullptr;
      for (const auto& t : p.teammates)
        if (t.id != p.id && (!nearest || sim::norm(t.p - p.p) < sim::norm(nearest->p - p.p))) nearest = &t;
      a.goal = nearest ? nearest->p : escape_goal(s, p);
      break;
    }
    case State::support: {
      // The request may be gone before the next decision (the caller was destroyed or left
      // Cooperate): then it searches on, rather than heading for a stale point.
      const Contact* threat = find(p.seen, c.help_threat);
      if (threat) a.face = threat->p;
      a.goal = threat              ? approach(p.p, threat->p, standoff)
               : c.help_requested ? approach(p.p, c.help_at, 1.0)
                                  : search_goal(s, p, memory.map);
      break;
    }
  }
  return a;
}

}  // namespace swarm::agent
