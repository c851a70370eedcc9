#include "swarm/perception/perception_config.hpp"

#include <filesystem>
#include <limits>

#include "swarm/core/error.hpp"
#include "swarm/core/yaml.hpp"

namespace swarm::perception {

PerceptionConfig load_perception_config(const std::string& path) {
  yaml::Fields top(yaml::load_file(path, "perception config"), path);
  PerceptionConfig c;
  auto cal = top.get("calibration");
  std::filesystem::path cal_path = cal.text();
  if (cal_path.is_relative()) cal_path = std::filesystem::path(path).parent_path() / cal_path;
  c.calibration = cal_path.lexically_normal().string();
  try {
    c.camera.intrinsics = load_calibration(c.calibration);
  } catch (const Error& e) {
    cal.fail(e.what());
  }
  constexpr double kAny = std::numeric_limits<double>::infinity();
  c.onboard = top.has("camera_to_vehicle");
  if (c.onboard && top.has("camera_to_arena"))
    top.get("camera_to_vehicle").fail("a camera is fixed (camera_to_arena) or on a vehicle (camera_to_vehicle), not both");
  {
    auto s = top.sub(c.onboard ? "camera_to_vehicle" : "camera_to_arena");
    auto pos = s.get("position_m").numbers(3, -kAny, kAny);
    auto rpy = s.get("rpy_deg").numbers(3, -kAny, kAny);
    auto& pose = c.onboard ? c.mount : c.camera.pose;
    pose.position_m = {pos[0], pos[1], pos[2]};
    pose.rotation = rotation_from_rpy_deg(rpy[0], rpy[1], rpy[2]);
  }
  if (c.onboard) c.method = PoseMethod::pnp;
  if (top.has("tag")) {
    auto s = top.sub("tag");
    if (auto fam = s.find("family"); fam && fam->text() != "tag36h11") fam->fail("only tag36h11 is supported");
    c.tag.size_m = s.number_or("size_m", c.tag.size_m, 1e-3, 10.0);
    c.tag.x_m = s.number_or("x_m", c.tag.x_m, -10.0, 10.0);
    c.tag.y_m = s.number_or("y_m", c.tag.y_m, -10.0, 10.0);
    c.tag.z_m = s.number_or("z_m", c.tag.z_m, -10.0, 10.0);
    c.tag.yaw_deg = s.number_or("yaw_deg", c.tag.yaw_deg, -360.0, 360.0);
    c.id_offset = s.integer_or("id_offset", c.id_offset, -1000, 65535);
  }
  if (top.has("detector")) {
    auto s = top.sub("detector");
    auto& d = c.detector;
    d.decimate = s.number_or("decimate", d.decimate, 1.0, 8.0);
    d.threads = s.integer_or("threads", d.threads, 1, 64);
    d.refine_edges = s.boolean_or("refine_edges", d.refine_edges);
    d.sigma = s.number_or("sigma", d.sigma, 0.0, 10.0);
    d.sharpening = s.number_or("sharpening", d.sharpening, 0.0, 10.0);
    d.max_hamming = s.integer_or("max_hamming", d.max_hamming, 0, 3);
    d.min_decision_margin = s.number_or("min_decision_margin", d.min_decision_margin, 0.0, 1000.0);
    d.min_white_black_diff = s.integer_or("min_white_black_diff", d.min_white_black_diff, 0, 255);
  }
  if (top.has("pose")) {
    auto s = top.sub("pose");
    c.method = s.choice_or<PoseMethod>("method", c.method, {{"plane", PoseMethod::plane}, {"pnp", PoseMethod::pnp}});
    c.min_quality = s.number_or("min_quality", c.min_quality, 0.0, 1.0);
    if (c.onboard && c.method != PoseMethod::pnp)
      s.get("method").fail("an onboard camera (camera_to_vehicle) localises from wall tags: the method is pnp");
  }
  top.finish();
  return c;
}

}  // namespace swarm::perception
