#include "swarm/cc/trainer.hpp"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <numeric>

#include "swarm/cc/rollout.hpp"
#include "swarm/core/error.hpp"

#include <fmt/format.h>

namespace swarm::cc {

std::uint64_t match_seed(std::uint64_t seed, int episode, int match) {
  std::uint64_t x = seed * 0x9E3779B97F4A7C15ull + static_cast<std::uint64_t>(episode) * 1000003ull + static_cast<std::uint64_t>(match);
  x ^= x >> 33;
  x *= 0xff51afd7ed558ccdull;
  x ^= x >> 33;
  return x % 1000000007ull + 1;
}

namespace {

// An episode's rollout in its log: red's outcomes (`outcome(m)` of each of `matches`),
// decisions, the mean forward, the time so far.
template <class Matches, class Outcome>
void tally(EpisodeLog& log, const Matches& matches, Outcome outcome, const RolloutStats& rs,
           std::chrono::steady_clock::time_point t0) {
  for (const auto& m : matches) {
    log.wins += outcome(m) == msg::MatchOutcome::red_win;
    log.losses += outcome(m) == msg::MatchOutcome::blue_win;
    log.draws += outcome(m) == msg::MatchOutcome::draw;
  }
  log.matches = static_cast<int>(matches.size());
  log.decisions = rs.decisions;
  log.inference_ms = rs.forwards ? rs.inference_ms / static_cast<double>(rs.forwards) : 0;
  log.rollout_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

Trainer::Trainer(TrainConfig config, sim::Scenario scenario)
    : config_(std::move(config)), scenario_(std::move(scenario)), ppo_(config_), rng_(config_.seed) {}

namespace {

agent::MatchOptions rollout_options(const TrainConfig& config) {
  agent::MatchOptions o;
  o.red.decider = agent::DeciderKind::pfsm_drl;
  o.red.decision_period_s = config.decision_period_s;
  o.blue.decider = agent::parse_decider(config.enemy);
  o.blue.decision_period_s = config.decision_period_s;
  return o;
}

std::uint64_t fnv1a(std::string_view text) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (unsigned char c : text) h = (h ^ c) * 0x100000001b3ull;
  return h;
}

}  // namespace

EpisodeRollout play_rollout(const TrainConfig& config, const sim::Scenario& scenario, int team_size, PolicyNet& net,
                            std::span<const MatchPlan> plans) {
  auto s = scenario;
  s.red.count = s.blue.count = team_size;
  auto o = rollout_options(config);
  net->eval();
  // Every match at once: one forward per tick over all their agents.
  std::vector<std::unique_ptr<RolloutServer>> servers;
  std::vector<agent::MatchOptions> options;
  for (const auto& p : plans) {
    o.seed = p.seed;
    servers.push_back(std::make_unique<RolloutServer>(msg::Team::red, config.reward, &net, true, p.sampler_seed));
    o.red_server = servers.back().get();
    options.push_back(o);
  }
  EpisodeRollout out;
  auto results = play_matches(s, options, config.rollout_threads, &out.stats);
  for (std::size_t m = 0; m < plans.size(); ++m) {
    MatchRollout r;
    r.match = plans[m].match;
    r.outcome = results[m].outcome;
    r.mean_reward = servers[m]->mean_reward();
    r.trajectories = servers[m]->take_trajectories();
    out.matches.push_back(std::move(r));
  }
  return out;
}

std::string rollout_config_hash(const TrainConfig& c, const sim::Scenario& s) {
  const auto& r = c.reward;
  std::string text = fmt::format("{}|{}|{}|{}|{}|{}|{}|{}|{}|{}|{}|{}|{}|{}|{}", c.decision_period_s, c.enemy, c.linear,
                                 r.r_s, r.r_c, r.lambda_d, r.deadlock_mass, r.lambda_j, r.eta, r.hit, r.team_kill, r.death,
                                 r.win, r.loss, c.rollout_threads);
  text += fmt::format("|{}|{}|{}|{}|{}|{}|{}|{}|{}|{}|{}|{}|{}|{}|{}|{}", s.name, s.width_m, s.height_m, s.vehicle_radius_m,
                      s.max_speed_mps, s.max_accel_mps2, s.detection_radius_m, s.attack_radius_m, s.attack_sector_deg,
                      s.missiles, s.hit_probability, s.missile_speed_mps, s.missile_max_flight_s, s.dt_s, s.max_steps,
                      s.obstacles.size());
  for (const auto& poly : s.obstacles)
    for (const auto& v : poly.vertices()) text += fmt::format("|{},{}", v.x, v.y);
  for (const auto* team : {&s.red, &s.blue})
    for (const auto& b : team->start)
      text += fmt::format("|{},{},{},{},{}", b.box.min.x, b.box.min.y, b.box.max.x, b.box.max.y, b.heading_deg.value_or(-999));
  return fmt::format("{:016x}", fnv1a(text));
}

int Trainer::team_size(int e) const { return config_.team_sizes[static_cast<std::size_t>(e) % config_.team_sizes.size()]; }

EpisodePlan Trainer::plan(int e) {
  EpisodePlan p;
  p.episode = e;
  p.team_size = team_size(e);
  for (int m = 0; m < config_.matches_per_episode; ++m)
    p.matches.push_back({static_cast<std::uint32_t>(m), match_seed(config_.seed, e, m), rng_()});
  return p;
}

EpisodeLog Trainer::episode(int e) {
  auto t0 = std::chrono::steady_clock::now();
  EpisodeLog log;
  log.episode = e;
  log.team_size = team_size(e);
  if (config_.es.population > 0) {
    auto s = scenario_;
    s.red.count = s.blue.count = log.team_size;
    auto o = rollout_options(config_);
    return es_episode(s, o, log, t0);
  }
  auto& net = ppo_.net();
  const auto plan = this->plan(e);
  auto rollout = source_ ? source_(plan, net) : play_rollout(config_, scenario_, plan.team_size, net, plan.matches);
  if (rollout.matches.size() != plan.matches.size())
    throw Error(fmt::format("episode {}: the rollout gave {} of {} matches", e, rollout.matches.size(), plan.matches.size()));
  tally(log, rollout.matches, [](const MatchRollout& m) { return m.outcome; }, rollout.stats, t0);
  std::vector<Trajectory> data;
  double reward = 0;
  for (auto& m : rollout.matches) {
    reward += m.mean_reward;
    for (auto& t : m.trajectories) data.push_back(std::move(t));
  }
  log.mean_reward = reward / log.matches;
  if (e == 0) {
    // The normaliser: mean and std of position and velocity over all agents' observed steps.
    double n = 0, sx = 0, sy = 0, sp = 0, sv = 0;
    for (const auto& t : data)
      for (const auto& smp : t)
        for (const auto& st : smp.obs.own_window) {
          n += 1;
          sx += st.motion.x_m;
          sy += st.motion.y_m;
        }
    if (n > 0) {
      Normaliser nm;
      nm.mean_x = static_cast<float>(sx / n);
      nm.mean_y = static_cast<float>(sy / n);
      for (const auto& t : data)
        for (const auto& smp : t)
          for (const auto& st : smp.obs.own_window) {
            sp += std::pow(st.motion.x_m - nm.mean_x, 2) + std::pow(st.motion.y_m - nm.mean_y, 2);
            sv += std::pow(st.motion.vx_mps, 2) + std::pow(st.motion.vy_mps, 2);
          }
      nm.std_p = static_cast<float>(std::max(0.1, std::sqrt(sp / (2 * n))));
      nm.std_v = static_cast<float>(std::max(0.05, std::sqrt(sv / (2 * n))));
      net->set_normaliser(nm);
    }
  }
  net->train();
  auto t1 = std::chrono::steady_clock::now();
  log.update = ppo_.update(data, rng_);
  log.update_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
  net->eval();
  log.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return log;
}

EpisodeLog Trainer::es_episode(const sim::Scenario& s, agent::MatchOptions o, EpisodeLog log,
                               std::chrono::steady_clock::time_point t0) {
  const auto& es = config_.es;
  auto& net = ppo_.net();
  auto* optimiser = ppo_.es_optimiser();
  if (!optimiser) throw Error("es: the evolution strategy moves the network's direct path; set network.direct: true");
  net->eval();
  // Antithetic pairs of noise on the direct path (25 rows of kDirect weights and a bias).
  constexpr std::size_t kDim = kStates * kStates * (kDirect + 1);
  const auto pairs = static_cast<std::size_t>(es.population);
  std::normal_distribution<float> normal(0, 1);
  std::vector<std::vector<float>> noise(pairs, std::vector<float>(kDim));
  // es.perturb: "conditions" the biases and the condition and missile inputs (PFSM-RL's
  // features; P^t's 25 inputs would add 25 dimensions per row that say what the conditions
  // say), "biases" the biases alone, "no_enemy" the weights of the no-enemy-in-view bit and of
  // the clock (the decisions with no enemy in view, and nothing else, move, and may change as
  // the match goes on), "context" those and the enemy-in-view bit's (a bias per logit for the
  // decisions with an enemy in view too), "all" every weight and bias of the path.
  std::array<bool, kDirect + 1> moves{};  // per input of a row (the last: the bias)
  for (std::size_t input = 0; input < moves.size(); ++input)
    moves[input] = es.perturb == "no_enemy"  ? input == kExtra + 1 || input == kExtra + 2
                   : es.perturb == "context" ? input >= kExtra && input < kDirect  // both bits and the clock
                   : es.perturb == "biases" ? input == kDirect
                   : es.perturb == "all"    ? true
                                            : input == kDirect || input < 9;  // "conditions"
  for (auto& n : noise)
    for (std::size_t j = 0; j < kDim; ++j) n[j] = moves[j % (kDirect + 1)] ? normal(rng_) : 0.0f;
  // Every member plays the episode's matches, the same seeds for all (common random numbers),
  // greedily: the decisions as evaluated.
  const auto matches = static_cast<std::size_t>(config_.matches_per_episode);
  std::vector<std::unique_ptr<RolloutServer>> servers;
  std::vector<agent::MatchOptions> options;
  // Members 0 .. 2 pairs - 1, then the centre (the path as it is: the learning curve).
  for (std::size_t i = 0; i <= 2 * pairs; ++i) {
    std::vector<float> delta(kDim);
    const float sign = i % 2 ? -1.0f : 1.0f;
    if (i < 2 * pairs)
      for (std::size_t j = 0; j < kDim; ++j) delta[j] = sign * static_cast<float>(es.sigma) * noise[i / 2][j];
    for (std::size_t m = 0; m < matches; ++m) {
      o.seed = match_seed(config_.seed, log.episode, static_cast<int>(m));
      servers.push_back(std::make_unique<RolloutServer>(msg::Team::red, config_.reward, &net, false, o.seed));
      servers.back()->perturb(delta);
      o.red_server = servers.back().get();
      options.push_back(o);
    }
  }
  RolloutStats rs;
  auto results = play_matches(s, options, config_.rollout_threads, &rs);
  std::vector<double> fitness(2 * pairs, 0.0);
  const auto population = static_cast<std::ptrdiff_t>(2 * pairs * matches);
  for (auto r = results.begin() + population; r != results.end(); ++r) {
    ++log.centre_matches;
    log.centre_wins += r->outcome == msg::MatchOutcome::red_win;
  }
  results.resize(static_cast<std::size_t>(population));
  tally(log, results, [](const agent::MatchResult& r) { return r.outcome; }, rs, t0);
  for (std::size_t k = 0; k < results.size(); ++k) {
    const auto& r = results[k];
    const bool won = r.outcome == msg::MatchOutcome::red_win, lost = r.outcome == msg::MatchOutcome::blue_win;
    fitness[k / matches] += (won ? es.win : lost ? -es.loss : -es.draw) +
                            es.kills * (r.red.kills - r.blue.kills) / static_cast<double>(log.team_size) -
                            es.switches * r.red.mean.switches_per_min / 100.0;
  }
  for (auto& f : fitness) f /= static_cast<double>(matches);
  // Centred ranks (ties share their mean rank): the step does not depend on the fitness scale.
  std::vector<std::size_t> order(fitness.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](auto a, auto b) { return fitness[a] < fitness[b]; });
  std::vector<double> rank(fitness.size());
  for (std::size_t a = 0; a < order.size();) {
    std::size_t b = a;
    while (b < order.size() && fitness[order[b]] == fitness[order[a]]) ++b;
    for (std::size_t k = a; k < b; ++k) rank[order[k]] = (a + b - 1) / 2.0 / static_cast<double>(order.size() - 1) - 0.5;
    a = b;
  }
  // The ascent direction, handed to Adam as a descent gradient.
  auto grad = torch::zeros({static_cast<std::int64_t>(kDim)});
  auto* g = grad.data_ptr<float>();
  for (std::size_t i = 0; i < pairs; ++i) {
    const double w = (rank[2 * i] - rank[2 * i + 1]) / (2.0 * static_cast<double>(pairs) * es.sigma);
    for (std::size_t j = 0; j < kDim; ++j) g[j] -= static_cast<float>(w * noise[i][j]);
  }
  grad = grad.view({kStates * kStates, kDirect + 1});
  auto& direct = net->direct();
  direct->weight.mutable_grad() = grad.narrow(1, 0, kDirect).clone();
  direct->bias.mutable_grad() = grad.select(1, kDirect).clone();
  optimiser->step();
  log.mean_reward = std::accumulate(fitness.begin(), fitness.end(), 0.0) / static_cast<double>(fitness.size());
  log.update.samples = rs.decisions;
  log.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return log;
}

void Trainer::run(const std::string& checkpoint, bool resume, const std::function<void(const EpisodeLog&)>& on_episode,
                  const std::atomic<bool>* stop) {
  if (resume && !checkpoint.empty() && std::filesystem::exists(checkpoint)) next_ = ppo_.load(checkpoint, rng_);
  while (next_ < config_.episodes && !(stop && *stop)) {
    auto log = episode(next_);
    ++next_;
    if (!checkpoint.empty()) ppo_.save(checkpoint, next_, rng_);
    if (on_episode) on_episode(log);
  }
}

}  // namespace swarm::cc
