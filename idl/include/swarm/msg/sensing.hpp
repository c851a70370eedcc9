// Plain C++ mirrors of idl/msg/Sensing.idl.
#pragma once

#include "swarm/msg/common.hpp"

namespace swarm::msg {

struct VehiclePose {
  static constexpr std::string_view idl_name = "swarm_idl::VehiclePose";
  std::uint16_t vehicle_id = 0;
  Team team = Team::red;
  PoseSource source = PoseSource::mocap;
  Motion2D motion;
  float yaw_rad = 0;
  float quality = 0;
  std::int64_t stamp_ns = 0;

  template <class Self, class V>
  static void fields(Self& m, V& v) {
    v.key("vehicle_id", m.vehicle_id);
    v.field("team", m.team);
    v.field("source", m.source);
    v.field("motion", m.motion);
    v.field("yaw_rad", m.yaw_rad);
    v.field("quality", m.quality);
    v.field("stamp_ns", m.stamp_ns);
  }
  bool operator==(const VehiclePose&) const = default;
};

struct Detection {
  static constexpr std::string_view idl_name = "swarm_idl::Detection";
  std::uint16_t vehicle_id = 0;
  Team team = Team::red;
  Motion2D motion;
  float range_m = 0;
  float bearing_rad = 0;

  template <class Self, class V>
  static void fields(Self& m, V& v) {
    v.field("vehicle_id", m.vehicle_id);
    v.field("team", m.team);
    v.field("motion", m.motion);
    v.field("range_m", m.range_m);
    v.field("bearing_rad", m.bearing_rad);
  }
  bool operator==(const Detection&) const = default;
};

struct Detections {
  static constexpr std::string_view idl_name = "swarm_idl::Detections";
  std::uint16_t observer_id = 0;
  std::uint32_t tick = 0;
  std::int64_t stamp_ns = 0;
  std::vector<Detection> seen;

  template <class Self, class V>
  static void fields(Self& m, V& v) {
    v.key("observer_id", m.observer_id);
    v.field("tick", m.tick);
    v.field("stamp_ns", m.stamp_ns);
    v.field("seen", m.seen, Bound{128});
  }
  bool operator==(const Detections&) const = default;
};

}  // namespace swarm::msg
