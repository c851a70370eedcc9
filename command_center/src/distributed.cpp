#include "swarm/cc/distributed.hpp"

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <algorithm>
#include <condition_variable>
#include <deque>
#include <mutex>
#include <optional>
#include <random>
#include <set>
#include <thread>

#include "swarm/core/error.hpp"
#include "swarm/core/host.hpp"
#include "swarm/dds/topics.hpp"
#include "swarm/msg/training.hpp"

namespace swarm::cc {
namespace {

using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

std::uint64_t random_id() {
  std::random_device rd;
  std::uint64_t id = (static_cast<std::uint64_t>(rd()) << 32) ^ rd() ^ static_cast<std::uint64_t>(::getpid());
  return id ? id : 1;
}

std::string host_pid() { return fmt::format("{}:{}", host_name(), ::getpid()); }

std::string short_id(std::uint64_t id) { return fmt::format("{:08x}", static_cast<std::uint32_t>(id >> 32)); }

}  // namespace

msg::Decision to_message(const Sample& s) {
  msg::Decision d;
  d.obs = s.obs;
  d.action = static_cast<std::uint8_t>(s.action);
  d.logp = s.logp;
  d.value = s.value;
  d.reward = s.reward;
  d.last = s.last;
  return d;
}

Sample from_message(const msg::Decision& d) {
  Sample s;
  s.obs = d.obs;
  s.action = d.action;
  s.logp = d.logp;
  s.value = d.value;
  s.reward = d.reward;
  s.last = d.last;
  return s;
}

std::vector<msg::Trajectory> to_messages(const MatchRollout& m) {
  std::vector<msg::Trajectory> out;
  const auto agents = static_cast<std::uint16_t>(m.trajectories.size());
  auto header = [&](std::uint16_t agent) {
    msg::Trajectory t;
    t.match = m.match;
    t.agents = agents;
    t.agent = agent;
    t.outcome = m.outcome;
    t.mean_reward = m.mean_reward;
    return t;
  };
  if (m.trajectories.empty()) out.push_back(header(0));
  for (std::uint16_t a = 0; a < agents; ++a) {
    const auto& traj = m.trajectories[a];
    if (traj.size() > msg::Trajectory::kMaxDecisions)
      throw Error(fmt::format("match {}: agent {} made {} decisions, more than the {} a trajectory message carries",
                              m.match, a, traj.size(), msg::Trajectory::kMaxDecisions));
    auto t = header(a);
    t.decisions.reserve(traj.size());
    for (const auto& s : traj) t.decisions.push_back(to_message(s));
    out.push_back(std::move(t));
  }
  return out;
}

MatchRollout from_messages(std::vector<msg::Trajectory> parts) {
  std::sort(parts.begin(), parts.end(), [](const auto& a, const auto& b) { return a.agent < b.agent; });
  MatchRollout r;
  if (parts.empty()) return r;
  r.match = parts.front().match;
  r.outcome = parts.front().outcome;
  r.mean_reward = parts.front().mean_reward;
  for (const auto& p : parts) {
    if (p.agents == 0) continue;
    Trajectory traj;
    traj.reserve(p.decisions.size());
    for (const auto& d : p.decisions) traj.push_back(from_message(d));
    r.trajectories.push_back(std::move(traj));
  }
  return r;
}

// ---------------------------------------------------------------------------------------------
// The learner's side

struct RemoteRollout::Impl {
  TrainConfig config;
  std::string hash;
  LearnerOptions options;
  std::uint64_t run = random_id();
  mutable std::mutex mu;
  std::condition_variable cv;
  std::map<std::uint64_t, WorkerView> workers;
  std::deque<msg::Trajectory> inbox;

  std::int64_t published_version = -1;
  std::uint64_t next_order = 1, stale = 0, reassigned = 0;
  bool started = false;
  // The DDS side last, so that it goes first: its callbacks (on_status, on_trajectory) use
  // everything above. (Declared before, it outlived mu and workers: a heartbeat arriving while
  // the learner was destroyed wrote into freed memory.)
  dds::Participant participant;
  dds::Writer<msg::ModelChunk> model_w;
  dds::Writer<msg::RolloutOrder> order_w;
  dds::Reader<msg::WorkerStatus> status_r;
  dds::Reader<msg::Trajectory> traj_r;

  struct Order {
    std::uint64_t worker = 0;
    std::vector<msg::MatchOrder> matches;
    std::map<std::uint32_t, std::vector<msg::Trajectory>> parts;
    std::size_t remaining = 0;
    double inference_ms = 0, rollout_s = 0;
    // When its worker first said it had finished it (a heartbeat's order_id).
    std::optional<Clock::time_point> finished;
    Clock::time_point finished_at(std::uint64_t worker_done, std::uint64_t id) {
      if (worker_done >= id && !finished) finished = Clock::now();
      return finished.value_or(Clock::now());
    }
  };

  void on_status(const msg::WorkerStatus& s) {
    std::lock_guard lock(mu);
    auto& w = workers[s.worker];
    const bool first = w.id == 0;
    w.id = s.worker;
    w.name = s.name;
    w.config_hash = s.config_hash;
    w.model_version = s.model_version;
    w.run = s.run;
    w.order_id = s.order_id;
    w.seen = Clock::now();
    if (first) {
      w.refused = s.config_hash != hash;
      if (w.refused)
        spdlog::warn(
            "learner: worker {} ({}) has config hash {}, ours is {}: refused (its training config or scenario differs)",
            s.name, short_id(s.worker), s.config_hash, hash);
      else
        spdlog::info("learner: worker {} ({}) joined", s.name, short_id(s.worker));
    }
    cv.notify_all();
  }

  void on_trajectory(const msg::Trajectory& t) {
    std::lock_guard lock(mu);
    inbox.push_back(t);
    cv.notify_all();
  }

  // Live, accepted workers, by id (under mu).
  std::vector<std::uint64_t> live() {
    std::vector<std::uint64_t> ids;
    const auto now = Clock::now();
    for (auto& [id, w] : workers) {
      const bool alive = !w.refused && std::chrono::duration<double>(now - w.seen).count() < options.worker_timeout_s;
      if (w.alive && !alive && !w.refused)
        spdlog::warn("learner: worker {} ({}) silent for {:.1f} s: taken for dead", w.name, short_id(id),
                     std::chrono::duration<double>(now - w.seen).count());
      w.alive = alive;
      if (alive) ids.push_back(id);
    }
    return ids;
  }

  void publish_model(const std::string& bytes, std::uint32_t version) {
    const auto chunk = static_cast<std::size_t>(msg::ModelChunk::kMaxBytes);
    const auto count = static_cast<std::uint32_t>((bytes.size() + chunk - 1) / chunk);
    for (std::uint32_t i = 0; i < count; ++i) {
      msg::ModelChunk c;
      c.index = i;
      c.run = run;
      c.version = version;
      c.count = count;
      c.size = static_cast<std::uint32_t>(bytes.size());
      const auto at = static_cast<std::size_t>(i) * chunk;
      c.data.assign(bytes.begin() + static_cast<std::ptrdiff_t>(at),
                    bytes.begin() + static_cast<std::ptrdiff_t>(std::min(bytes.size(), at + chunk)));
      if (!model_w.write(c))
        throw Error(fmt::format("learner: cannot publish chunk {} of model version {}", i, version));
    }
    published_version = version;
    spdlog::debug("learner: model version {} published ({} bytes, {} chunks)", version, bytes.size(), count);
  }

  void write_order(std::uint64_t worker, std::uint64_t id, const EpisodePlan& plan,
                   const std::vector<msg::MatchOrder>& m) {
    msg::RolloutOrder o;
    o.worker = worker;
    o.run = run;
    o.order_id = id;
    o.model_version = static_cast<std::uint32_t>(plan.episode);
    o.episode = static_cast<std::uint32_t>(plan.episode);
    o.team_size = static_cast<std::uint16_t>(plan.team_size);
    o.config_hash = hash;
    o.matches = m;
    if (!order_w.write(o)) throw Error(fmt::format("learner: cannot send order {} to worker {}", id, short_id(worker)));
  }
};

RemoteRollout::RemoteRollout(const TrainConfig& config, const sim::Scenario& scenario,
                             const dds::ParticipantOptions& dds, LearnerOptions options)
    : impl_(std::make_unique<Impl>()) {
  auto& m = *impl_;
  m.config = config;
  m.hash = rollout_config_hash(config, scenario);
  m.options = options;
  m.participant = dds::Participant::create(dds);
  m.model_w = m.participant.writer<msg::ModelChunk>(dds::topic::kTrainModel);
  m.order_w = m.participant.writer<msg::RolloutOrder>(dds::topic::kTrainOrder);
  m.status_r = m.participant.reader<msg::WorkerStatus>(
      dds::topic::kTrainWorker, {}, [&m](const msg::WorkerStatus& s, const dds::SampleInfo&) { m.on_status(s); });
  m.traj_r = m.participant.reader<msg::Trajectory>(
      dds::topic::kTrainTrajectory, {}, [&m](const msg::Trajectory& t, const dds::SampleInfo&) { m.on_trajectory(t); });
}

RemoteRollout::~RemoteRollout() = default;

EpisodeRollout RemoteRollout::play(const EpisodePlan& plan, const std::string& model, const std::atomic<bool>* stop) {
  auto& m = *impl_;
  const auto version = static_cast<std::uint32_t>(plan.episode);
  if (m.published_version != version) m.publish_model(model, version);
  std::unique_lock lock(m.mu);
  auto stopped = [&] { return stop && stop->load(); };
  // The first episode waits for --workers of them (or, after wait_s, goes on with those there).
  if (!m.started) {
    const auto t0 = Clock::now();
    spdlog::info("learner: waiting for {} worker(s) (config hash {})", m.options.workers, m.hash);
    while (static_cast<int>(m.live().size()) < m.options.workers && seconds_since(t0) < m.options.wait_s && !stopped())
      m.cv.wait_for(lock, 100ms);
    if (stopped()) throw Error("learner: stopped while waiting for workers");
    const auto n = m.live().size();
    if (n == 0)
      throw Error(
          fmt::format("learner: no rollout worker came within {:.0f} s (start `swarm rollout` on the same domain)",
                      m.options.wait_s));
    if (static_cast<int>(n) < m.options.workers)
      spdlog::warn("learner: {} of {} workers after {:.0f} s: going on with them", n, m.options.workers,
                   m.options.wait_s);
    m.started = true;
  }
  std::map<std::uint32_t, MatchRollout> done;
  std::map<std::uint64_t, Impl::Order> orders;
  std::vector<msg::MatchOrder> pending;
  for (const auto& p : plan.matches) pending.push_back({p.match, p.seed, p.sampler_seed});
  const std::size_t total = pending.size();
  auto idle_since = Clock::now();
  std::uint64_t decisions = 0;
  double inference_ms = 0;
  int answered_orders = 0;
  while (done.size() < total) {
    if (stopped()) throw Error(fmt::format("learner: stopped in episode {}", plan.episode));
    auto live = m.live();
    // Orders taken back: what came of them is dropped, their unfinished matches go back to the
    // pool. Those of dead workers, and those their worker says it finished with matches still
    // missing a while later (a trajectory that never came through).
    for (auto it = orders.begin(); it != orders.end();) {
      const auto& o = it->second;
      const auto& w = m.workers[o.worker];
      const bool dead = std::find(live.begin(), live.end(), o.worker) == live.end();
      const bool lost = !dead && w.run == m.run && w.order_id >= it->first &&
                        seconds_since(it->second.finished_at(w.order_id, it->first)) >= m.options.worker_timeout_s;
      if (!dead && !lost) {
        ++it;
        continue;
      }
      std::size_t back = 0;
      for (const auto& mo : o.matches)
        if (!done.count(mo.match)) pending.push_back(mo), ++back;
      if (dead)
        spdlog::warn("learner: order {} of worker {}: {} match(es) given to the others", it->first, short_id(o.worker),
                     back);
      else
        spdlog::warn("learner: worker {} finished order {} but {} match(es) did not arrive: played again", w.name,
                     it->first, back);
      ++m.reassigned;
      it = orders.erase(it);
    }
    if (!pending.empty()) {
      if (live.empty()) {
        if (seconds_since(idle_since) > m.options.wait_s)
          throw Error(
              fmt::format("learner: no live worker for {:.0f} s in episode {}", m.options.wait_s, plan.episode));
        m.cv.wait_for(lock, 100ms);
        continue;
      }
      std::sort(pending.begin(), pending.end(), [](const auto& a, const auto& b) { return a.match < b.match; });
      // Contiguous shares, one order per live worker (fewer when there are fewer matches).
      const std::size_t k = std::min(live.size(), pending.size());
      for (std::size_t w = 0; w < k; ++w) {
        std::vector<msg::MatchOrder> share(pending.begin() + static_cast<std::ptrdiff_t>(pending.size() * w / k),
                                           pending.begin() + static_cast<std::ptrdiff_t>(pending.size() * (w + 1) / k));
        const auto id = m.next_order++;
        Impl::Order o;
        o.worker = live[w];
        o.matches = share;
        o.remaining = share.size();
        m.write_order(live[w], id, plan, share);
        orders.emplace(id, std::move(o));
      }
      pending.clear();
    }
    idle_since = Clock::now();
    // Trajectories in: a match is whole when all its agents' are.
    while (!m.inbox.empty()) {
      auto t = std::move(m.inbox.front());
      m.inbox.pop_front();
      auto it = orders.find(t.order_id);
      if (t.run != m.run || t.model_version != version || it == orders.end() || done.count(t.match)) {
        ++m.stale;
        continue;
      }
      auto& o = it->second;
      auto& parts = o.parts[t.match];
      const std::uint32_t match = t.match;
      const std::size_t want = std::max<std::size_t>(t.agents, 1);
      o.inference_ms = t.inference_ms;
      o.rollout_s = t.rollout_s;
      parts.push_back(std::move(t));
      if (parts.size() < want) continue;
      auto r = from_messages(std::move(parts));
      for (const auto& traj : r.trajectories) {
        decisions += traj.size();
        m.workers[o.worker].used += traj.size();
      }
      done.emplace(match, std::move(r));
      o.parts.erase(match);
      if (--o.remaining == 0) {
        inference_ms += o.inference_ms;
        m.workers[o.worker].used_s += o.rollout_s;
        ++answered_orders;
        orders.erase(it);
      }
    }
    if (done.size() < total) m.cv.wait_for(lock, 100ms);
  }
  EpisodeRollout out;
  for (const auto& p : plan.matches) out.matches.push_back(std::move(done.at(p.match)));
  out.stats.decisions = static_cast<std::int64_t>(decisions);
  out.stats.inference_ms = inference_ms;
  out.stats.forwards = answered_orders;
  return out;
}

void RemoteRollout::finish() {
  auto& m = *impl_;
  std::vector<std::uint64_t> ids;
  {
    std::lock_guard lock(m.mu);
    for (const auto& [id, w] : m.workers)
      if (!w.refused) ids.push_back(id);
  }
  EpisodePlan none;
  for (auto id : ids) m.write_order(id, m.next_order++, none, {});
  m.order_w.wait_acknowledged(2s);
}

std::vector<WorkerView> RemoteRollout::workers() const {
  std::lock_guard lock(impl_->mu);
  std::vector<WorkerView> out;
  for (const auto& [id, w] : impl_->workers) out.push_back(w);
  return out;
}

std::uint64_t RemoteRollout::stale() const {
  std::lock_guard lock(impl_->mu);
  return impl_->stale;
}
std::uint64_t RemoteRollout::reassigned() const {
  std::lock_guard lock(impl_->mu);
  return impl_->reassigned;
}
std::uint64_t RemoteRollout::run_id() const { return impl_->run; }
std::string RemoteRollout::describe() const { return impl_->participant.describe(); }

// ---------------------------------------------------------------------------------------------
// The worker's side

struct RolloutWorker::Impl {
  TrainConfig config;
  sim::Scenario scenario;
  WorkerOptions options;
  std::string hash;
  std::uint64_t id = random_id();
  std::mutex mu;
  std::condition_variable cv;
  msg::WorkerStatus status;
  struct Assembly {
    std::uint32_t count = 0, size = 0;
    std::map<std::uint32_t, std::vector<std::uint8_t>> chunks;
  };
  std::map<std::pair<std::uint64_t, std::uint32_t>, Assembly> assemblies;
  // The newest whole model: (run, version) and its bytes.
  std::pair<std::uint64_t, std::uint32_t> whole_key{0, 0};
  std::string whole;
  // Orders in arrival order: a learner may give a busy worker a second one (matches of a dead
  // worker) before it took the first.
  std::deque<msg::RolloutOrder> orders;
  // The DDS side last, so that it goes first (its callbacks use everything above).
  dds::Participant participant;
  dds::Writer<msg::WorkerStatus> status_w;
  dds::Writer<msg::Trajectory> traj_w;
  dds::Reader<msg::ModelChunk> model_r;
  dds::Reader<msg::RolloutOrder> order_r;

  void on_chunk(const msg::ModelChunk& c) {
    std::lock_guard lock(mu);
    const std::pair key{c.run, c.version};
    if (!whole.empty() && key == whole_key) return;
    auto& a = assemblies[key];
    a.count = c.count;
    a.size = c.size;
    a.chunks[c.index] = c.data;
    if (a.chunks.size() < a.count) return;
    std::string bytes;
    bytes.reserve(a.size);
    for (const auto& [i, d] : a.chunks) bytes.append(d.begin(), d.end());
    if (bytes.size() != a.size) {
      spdlog::warn("rollout: model version {} came as {} bytes, {} announced: dropped", c.version, bytes.size(),
                   a.size);
      assemblies.erase(key);
      return;
    }
    whole_key = key;
    whole = std::move(bytes);
    // Older versions (and other learner runs) will not be asked for: a worker plays the newest.
    std::erase_if(assemblies,
                  [&](const auto& kv) { return kv.first.first != key.first || kv.first.second <= key.second; });
    if (status.run != key.first) status.order_id = 0;  // order ids count per learner run
    status.run = key.first;
    status.model_version = key.second;
    cv.notify_all();
  }

  void on_order(const msg::RolloutOrder& o) {
    std::lock_guard lock(mu);
    if (o.worker != id) return;
    if (!orders.empty() && orders.back().run == o.run && orders.back().order_id == o.order_id) return;
    orders.push_back(o);
    cv.notify_all();
  }
};

RolloutWorker::RolloutWorker(const TrainConfig& config, const sim::Scenario& scenario,
                             const dds::ParticipantOptions& dds, WorkerOptions options)
    : impl_(std::make_unique<Impl>()) {
  auto& m = *impl_;
  m.config = config;
  m.scenario = scenario;
  m.options = std::move(options);
  if (m.options.name.empty()) m.options.name = host_pid();
  m.hash = rollout_config_hash(config, scenario);
  m.status.worker = m.id;
  m.status.name = m.options.name.substr(0, 64);
  m.status.config_hash = m.hash;
  m.participant = dds::Participant::create(dds);
  m.status_w = m.participant.writer<msg::WorkerStatus>(dds::topic::kTrainWorker);
  m.traj_w = m.participant.writer<msg::Trajectory>(dds::topic::kTrainTrajectory);
  m.model_r = m.participant.reader<msg::ModelChunk>(
      dds::topic::kTrainModel, {}, [&m](const msg::ModelChunk& c, const dds::SampleInfo&) { m.on_chunk(c); });
  dds::EndpointOptions mine;
  msg::RolloutOrder key;
  key.worker = m.id;
  mine.instance = dds::instance_of(key);
  m.order_r = m.participant.reader<msg::RolloutOrder>(
      dds::topic::kTrainOrder, mine, [&m](const msg::RolloutOrder& o, const dds::SampleInfo&) { m.on_order(o); });
}

RolloutWorker::~RolloutWorker() = default;
std::uint64_t RolloutWorker::id() const { return impl_->id; }
std::string RolloutWorker::describe() const { return impl_->participant.describe(); }

int RolloutWorker::run(const std::atomic<bool>& stop) {
  auto& m = *impl_;
  const auto t0 = Clock::now();
  std::atomic<bool> quit{false};
  bool beat_now = false;  // under m.mu: an order just finished, say so at once
  // Heartbeats on their own thread: a long rollout must not look like a dead worker.
  std::thread beat([&] {
    std::unique_lock lock(m.mu);
    while (!quit) {
      auto s = m.status;
      lock.unlock();
      m.status_w.write(s);
      lock.lock();
      m.cv.wait_for(lock, std::chrono::duration<double>(m.options.heartbeat_s),
                    [&] { return quit.load() || beat_now; });
      beat_now = false;
    }
  });
  struct Join {
    std::thread& t;
    std::atomic<bool>& q;
    Impl& m;
    ~Join() {
      {
        std::lock_guard lock(m.mu);
        q = true;
      }
      m.cv.notify_all();
      t.join();
    }
  } join{beat, quit, m};
  spdlog::info("rollout {}: worker {} (config hash {}), waiting for orders", m.options.name, short_id(m.id), m.hash);
  std::pair<std::uint64_t, std::uint64_t> last{0, 0};  // the last order taken: (learner run, order id)
  int played = 0;
  std::string hash_refused_for;
  LoadedModel model;
  std::pair<std::uint64_t, std::uint32_t> model_key{0, 0};
  std::unique_lock lock(m.mu);
  for (;;) {
    if (stop) break;
    if (m.options.duration_s > 0 && seconds_since(t0) >= m.options.duration_s) break;
    // Orders of a learner that has since restarted (a newer run's order is queued) are skipped.
    while (m.orders.size() > 1 && m.orders.front().run != m.orders.back().run) m.orders.pop_front();
    if (!m.orders.empty() && std::pair{m.orders.front().run, m.orders.front().order_id} == last) m.orders.pop_front();
    if (m.orders.empty()) {
      m.cv.wait_for(lock, 100ms);
      continue;
    }
    auto o = m.orders.front();
    const std::pair want{o.run, o.model_version};
    // An order for an older model of the same run: the learner has moved on (it had those
    // matches played elsewhere), so nobody waits for it.
    if (!o.matches.empty() && m.whole_key.first == o.run && m.whole_key.second > o.model_version) {
      spdlog::info("rollout {}: order {} is for model version {}, the learner is at {}: skipped", m.options.name,
                   o.order_id, o.model_version, m.whole_key.second);
      last = {o.run, o.order_id};
      m.orders.pop_front();
      continue;
    }
    if (!o.matches.empty() && o.config_hash == m.hash && model_key != want &&
        (m.whole.empty() || m.whole_key != want)) {
      m.cv.wait_for(lock, 100ms);  // its model is not here yet
      continue;
    }
    m.orders.pop_front();
    if (o.matches.empty()) {
      last = {o.run, o.order_id};
      spdlog::info("rollout {}: the learner says the run is over ({} order(s) played)", m.options.name, played);
      if (m.options.exit_with_learner) break;
      continue;
    }
    if (o.config_hash != m.hash) {
      if (hash_refused_for != o.config_hash)
        spdlog::error("rollout {}: the learner's config hash {} is not ours ({}): its orders are not played",
                      m.options.name, o.config_hash, m.hash);
      hash_refused_for = o.config_hash;
      last = {o.run, o.order_id};
      continue;
    }
    if (model_key != want) {
      auto bytes = m.whole;
      lock.unlock();
      try {
        model = load_model_bytes(bytes, fmt::format("model version {} from the learner", o.model_version));
        model_key = want;
      } catch (const Error& e) {
        spdlog::error("rollout {}: {}", m.options.name, e.what());
        lock.lock();
        last = {o.run, o.order_id};
        continue;
      }
      lock.lock();
    }
    lock.unlock();
    spdlog::info("rollout {}: order {} (episode {}, {} matches {}v{}, model version {}): playing", m.options.name,
                 o.order_id, o.episode, o.matches.size(), o.team_size, o.team_size, o.model_version);
    std::vector<MatchPlan> plans;
    for (const auto& mo : o.matches) plans.push_back({mo.match, mo.seed, mo.sampler_seed});
    const auto r0 = Clock::now();
    auto rollout = play_rollout(m.config, m.scenario, o.team_size, model.net, plans);
    const double rollout_s = seconds_since(r0);
    const double inference =
        rollout.stats.forwards ? rollout.stats.inference_ms / static_cast<double>(rollout.stats.forwards) : 0;
    std::size_t sent = 0;
    for (const auto& match : rollout.matches)
      for (auto& t : to_messages(match)) {
        t.worker = m.id;
        t.run = o.run;
        t.order_id = o.order_id;
        t.model_version = o.model_version;
        t.episode = o.episode;
        t.inference_ms = inference;
        t.rollout_s = rollout_s;
        // Reliable and keep all: a write that times out is the learner not keeping up (or a
        // dead learner whose reader has not expired yet): wait and write it again.
        bool said = false;
        while (!m.traj_w.write(t) && !stop) {
          if (!said)
            spdlog::warn(
                "rollout {}: the learner does not take trajectories yet (flow control, or a learner that died "
                "and has not expired): waiting",
                m.options.name);
          said = true;
          m.traj_w.wait_acknowledged(1s);
        }
        ++sent;
      }
    spdlog::info(
        "rollout {}: order {} (episode {}, {} matches {}v{}) played in {:.2f} s, {} decisions ({:.0f}/s), {} "
        "trajectories sent",
        m.options.name, o.order_id, o.episode, plans.size(), o.team_size, o.team_size, rollout_s,
        rollout.stats.decisions, rollout_s > 0 ? static_cast<double>(rollout.stats.decisions) / rollout_s : 0.0, sent);
    ++played;
    last = {o.run, o.order_id};
    lock.lock();
    m.status.order_id = o.order_id;
    m.status.decisions += static_cast<std::uint64_t>(rollout.stats.decisions);
    m.status.rollout_s += rollout_s;
    beat_now = true;
    m.cv.notify_all();
  }
  lock.unlock();
  m.traj_w.wait_acknowledged(2s);
  return played;
}

}  // namespace swarm::cc
