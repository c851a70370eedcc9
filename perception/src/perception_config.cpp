#include "swarm/perception/perception_config.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <set>

#include "swarm/core/error.hpp"

namespace swarm::perception {
namespace {

// One mapping of the file: typed look-ups with their range, errors with file:line:column.
struct Section {
  YAML::Node node;
  std::string file, path;
  std::set<std::string> known;

  [[noreturn]] void fail(const YAML::Node& n, const std::string& key, const std::string& why) const {
    auto m = n.Mark();
    auto where = m.line >= 0 ? fmt::format("{}:{}:{}", file, m.line + 1, m.column + 1) : file;
    auto field = path.empty() ? key : key.empty() ? path : path + "." + key;
    throw Error(fmt::format("{}: field '{}': {}", where, field, why));
  }
  YAML::Node at(const std::string& key, bool required) {
    known.insert(key);
    auto n = node[key];
    if (!n && required) fail(node, key, "missing");
    return n;
  }
  template <class T>
  T value(const std::string& key, T fallback, T lo, T hi) {
    auto n = at(key, false);
    if (!n) return fallback;
    T v{};
    try {
      v = n.as<T>();
    } catch (const YAML::Exception&) {
      fail(n, key, "must be a number");
    }
    if (!(v >= lo && v <= hi)) fail(n, key, fmt::format("{} is out of range [{}, {}]", v, lo, hi));
    return v;
  }
  Section sub(const std::string& key) {
    auto n = at(key, false);
    if (n && !n.IsMap()) fail(n, key, "must be a mapping");
    return {n ? n : YAML::Node(YAML::NodeType::Map), file, path.empty() ? key : path + "." + key, {}};
  }
  void no_unknown() const {
    for (const auto& kv : node)
      if (!known.count(kv.first.as<std::string>())) fail(kv.first, kv.first.as<std::string>(), "unknown field");
  }
};

}  // namespace

PerceptionConfig load_perception_config(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw Error(fmt::format("perception config {}: cannot open the file", path));
  } catch (const YAML::ParserException& e) {
    throw Error(fmt::format("{}:{}:{}: malformed YAML: {}", path, e.mark.line + 1, e.mark.column + 1, e.msg));
  }
  if (!root.IsMap()) throw Error(fmt::format("{}: must be a mapping", path));
  PerceptionConfig c;
  Section top{root, path, "", {}};
  auto cal = top.at("calibration", true);
  std::filesystem::path cal_path = cal.as<std::string>();
  if (cal_path.is_relative()) cal_path = std::filesystem::path(path).parent_path() / cal_path;
  c.calibration = cal_path.lexically_normal().string();
  try {
    c.camera.intrinsics = load_calibration(c.calibration);
  } catch (const Error& e) {
    top.fail(cal, "calibration", e.what());
  }
  {
    auto s = top.sub("camera_to_arena");
    auto pos = s.at("position_m", true);
    if (!pos.IsSequence() || pos.size() != 3) s.fail(pos, "position_m", "expected [x, y, z]");
    auto rpy = s.at("rpy_deg", true);
    if (!rpy.IsSequence() || rpy.size() != 3) s.fail(rpy, "rpy_deg", "expected [roll, pitch, yaw]");
    try {
      c.camera.pose.position_m = {pos[0].as<double>(), pos[1].as<double>(), pos[2].as<double>()};
      c.camera.pose.rotation = rotation_from_rpy_deg(rpy[0].as<double>(), rpy[1].as<double>(), rpy[2].as<double>());
    } catch (const YAML::Exception&) {
      s.fail(pos, "", "numbers expected");
    }
    s.no_unknown();
  }
  {
    auto s = top.sub("tag");
    auto fam = s.at("family", false);
    if (fam && fam.as<std::string>() != "tag36h11") s.fail(fam, "family", "only tag36h11 is supported");
    c.tag.size_m = s.value("size_m", c.tag.size_m, 1e-3, 10.0);
    c.tag.x_m = s.value("x_m", c.tag.x_m, -10.0, 10.0);
    c.tag.y_m = s.value("y_m", c.tag.y_m, -10.0, 10.0);
    c.tag.z_m = s.value("z_m", c.tag.z_m, -10.0, 10.0);
    c.tag.yaw_deg = s.value("yaw_deg", c.tag.yaw_deg, -360.0, 360.0);
    c.id_offset = s.value("id_offset", c.id_offset, -1000, 65535);
    s.no_unknown();
  }
  {
    auto s = top.sub("detector");
    auto& d = c.detector;
    d.decimate = s.value("decimate", d.decimate, 1.0, 8.0);
    d.threads = s.value("threads", d.threads, 1, 64);
    auto refine = s.at("refine_edges", false);
    if (refine) {
      try {
        d.refine_edges = refine.as<bool>();
      } catch (const YAML::Exception&) {
        s.fail(refine, "refine_edges", "must be true or false");
      }
    }
    d.sigma = s.value("sigma", d.sigma, 0.0, 10.0);
    d.sharpening = s.value("sharpening", d.sharpening, 0.0, 10.0);
    d.max_hamming = s.value("max_hamming", d.max_hamming, 0, 3);
    d.min_decision_margin = s.value("min_decision_margin", d.min_decision_margin, 0.0, 1000.0);
    d.min_white_black_diff = s.value("min_white_black_diff", d.min_white_black_diff, 0, 255);
    s.no_unknown();
  }
  {
    auto s = top.sub("pose");
    auto m = s.at("method", false);
    if (m) {
      auto v = m.as<std::string>();
      if (v == "plane") c.method = PoseMethod::plane;
      else if (v == "pnp") c.method = PoseMethod::pnp;
      else s.fail(m, "method", fmt::format("expected plane or pnp, got '{}'", v));
    }
    c.min_quality = s.value("min_quality", c.min_quality, 0.0, 1.0);
    s.no_unknown();
  }
  top.no_unknown();
  return c;
}

}  // namespace swarm::perception
