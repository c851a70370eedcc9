// Plain C++ mirrors of idl/msg/Camera.idl.
#pragma once

#include "swarm/msg/fields.hpp"

namespace swarm::msg {

enum class PixelFormat : std::uint32_t { mono8, bgr8 };
constexpr std::array<std::string_view, 2> kPixelFormatLabels{"PIXEL_MONO8", "PIXEL_BGR8"};
constexpr std::span<const std::string_view> labels(PixelFormat) { return kPixelFormatLabels; }
constexpr std::string_view idl_name(PixelFormat) { return "PixelFormat"; }

struct CameraFrame {
  static constexpr std::string_view idl_name = "swarm_idl::CameraFrame";
  std::uint16_t camera_id = 0;
  std::uint32_t sequence_number = 0;
  std::int64_t stamp_ns = 0;
  std::uint16_t width_px = 0;
  std::uint16_t height_px = 0;
  PixelFormat format = PixelFormat::mono8;
  std::uint32_t step_bytes = 0;
  std::vector<std::uint8_t> data;

  template <class Self, class V>
  static void fields(Self& m, V& v) {
    v.key("camera_id", m.camera_id);
    v.field("sequence_number", m.sequence_number);
    v.field("stamp_ns", m.stamp_ns);
    v.field("width_px", m.width_px);
    v.field("height_px", m.height_px);
    v.field("format", m.format);
    v.field("step_bytes", m.step_bytes);
    v.field("data", m.data, Bound{2764800});
  }
  bool operator==(const CameraFrame&) const = default;
};

}  // namespace swarm::msg
