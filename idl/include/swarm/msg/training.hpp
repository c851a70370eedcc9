// Plain C++ mirrors of idl/msg/Training.idl.
#pragma once

#include "swarm/msg/agent.hpp"
#include "swarm/msg/world.hpp"

namespace swarm::msg {

struct ModelChunk {
  static constexpr std::string_view idl_name = "swarm_idl::ModelChunk";
  static constexpr std::uint32_t kMaxBytes = 262144;
  std::uint32_t index = 0;
  std::uint64_t run = 0;
  std::uint32_t version = 0;
  std::uint32_t count = 0;
  std::uint32_t size = 0;
  std::vector<std::uint8_t> data;

  template <class Self, class V>
  static void fields(Self& m, V& v) {
    v.key("index", m.index);
    v.field("run", m.run);
    v.field("version", m.version);
    v.field("count", m.count);
    v.field("size", m.size);
    v.field("data", m.data, Bound{kMaxBytes});
  }
  bool operator==(const ModelChunk&) const = default;
};

struct WorkerStatus {
  static constexpr std::string_view idl_name = "swarm_idl::WorkerStatus";
  std::uint64_t worker = 0;
  std::string name;
  std::string config_hash;
  std::uint64_t run = 0;
  std::uint32_t model_version = 0;
  std::uint64_t order_id = 0;
  std::uint64_t decisions = 0;
  double rollout_s = 0;

  template <class Self, class V>
  static void fields(Self& m, V& v) {
    v.key("worker", m.worker);
    v.field("name", m.name, Bound{64});
    v.field("config_hash", m.config_hash, Bound{16});
    v.field("run", m.run);
    v.field("model_version", m.model_version);
    v.field("order_id", m.order_id);
    v.field("decisions", m.decisions);
    v.field("rollout_s", m.rollout_s);
  }
  bool operator==(const WorkerStatus&) const = default;
};

struct MatchOrder {
  static constexpr std::string_view idl_name = "swarm_idl::MatchOrder";
  std::uint32_t match = 0;
  std::uint64_t seed = 0;
  std::uint64_t sampler_seed = 0;

  template <class Self, class V>
  static void fields(Self& m, V& v) {
    v.field("match", m.match);
    v.field("seed", m.seed);
    v.field("sampler_seed", m.sampler_seed);
  }
  bool operator==(const MatchOrder&) const = default;
};

struct RolloutOrder {
  static constexpr std::string_view idl_name = "swarm_idl::RolloutOrder";
  std::uint64_t worker = 0;
  std::uint64_t run = 0;
  std::uint64_t order_id = 0;
  std::uint32_t model_version = 0;
  std::uint32_t episode = 0;
  std::uint16_t team_size = 0;
  std::string config_hash;
  std::vector<MatchOrder> matches;

  template <class Self, class V>
  static void fields(Self& m, V& v) {
    v.key("worker", m.worker);
    v.field("run", m.run);
    v.field("order_id", m.order_id);
    v.field("model_version", m.model_version);
    v.field("episode", m.episode);
    v.field("team_size", m.team_size);
    v.field("config_hash", m.config_hash, Bound{16});
    v.field("matches", m.matches, Bound{4096});
  }
  bool operator==(const RolloutOrder&) const = default;
};

struct Decision {
  static constexpr std::string_view idl_name = "swarm_idl::Decision";
  Observation obs;
  std::uint8_t action = 0;
  float logp = 0;
  float value = 0;
  float reward = 0;
  bool last = false;

  template <class Self, class V>
  static void fields(Self& m, V& v) {
    v.field("obs", m.obs);
    v.field("action", m.action);
    v.field("logp", m.logp);
    v.field("value", m.value);
    v.field("reward", m.reward);
    v.field("last", m.last);
  }
  bool operator==(const Decision&) const = default;
};

struct Trajectory {
  static constexpr std::string_view idl_name = "swarm_idl::Trajectory";
  std::uint64_t worker = 0;
  std::uint64_t run = 0;
  std::uint64_t order_id = 0;
  std::uint32_t model_version = 0;
  std::uint32_t episode = 0;
  std::uint32_t match = 0;
  std::uint16_t agents = 0;
  std::uint16_t agent = 0;
  MatchOutcome outcome = MatchOutcome::none;
  double mean_reward = 0;
  double inference_ms = 0;
  double rollout_s = 0;
  static constexpr std::uint32_t kMaxDecisions = 2048;
  std::vector<Decision> decisions;

  template <class Self, class V>
  static void fields(Self& m, V& v) {
    v.field("worker", m.worker);
    v.field("run", m.run);
    v.field("order_id", m.order_id);
    v.field("model_version", m.model_version);
    v.field("episode", m.episode);
    v.field("match", m.match);
    v.field("agents", m.agents);
    v.field("agent", m.agent);
    v.field("outcome", m.outcome);
    v.field("mean_reward", m.mean_reward);
    v.field("inference_ms", m.inference_ms);
    v.field("rollout_s", m.rollout_s);
    v.field("decisions", m.decisions, Bound{kMaxDecisions});
  }
  bool operator==(const Trajectory&) const = default;
};

}  // namespace swarm::msg
