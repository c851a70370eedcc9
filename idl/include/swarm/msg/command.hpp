// Plain C++ mirrors of idl/msg/Command.idl.
#pragma once

#include "swarm/msg/common.hpp"

namespace swarm::msg {

struct VelocityCommand {
  static constexpr std::string_view idl_name = "swarm_idl::VelocityCommand";
  std::uint16_t vehicle_id = 0;
  std::uint32_t tick = 0;
  float vx_mps = 0;
  float vy_mps = 0;
  std::uint32_t fires_total = 0;
  std::int64_t stamp_ns = 0;

  template <class Self, class V>
  static void fields(Self& m, V& v) {
    v.key("vehicle_id", m.vehicle_id);
    v.field("tick", m.tick);
    v.field("vx_mps", m.vx_mps);
    v.field("vy_mps", m.vy_mps);
    v.field("fires_total", m.fires_total);
    v.field("stamp_ns", m.stamp_ns);
  }
  bool operator==(const VelocityCommand&) const = default;
};

struct FireCommand {
  static constexpr std::string_view idl_name = "swarm_idl::FireCommand";
  std::uint16_t shooter_id = 0;
  std::uint16_t target_id = 0;
  std::uint32_t tick = 0;
  std::int64_t stamp_ns = 0;

  template <class Self, class V>
  static void fields(Self& m, V& v) {
    v.field("shooter_id", m.shooter_id);
    v.field("target_id", m.target_id);
    v.field("tick", m.tick);
    v.field("stamp_ns", m.stamp_ns);
  }
  bool operator==(const FireCommand&) const = default;
};

}  // namespace swarm::msg
