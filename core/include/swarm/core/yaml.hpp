// Reading one YAML mapping with errors that name the file, line, column and field, and
// refusing unknown keys: the scenario loader and the training config share it.
#pragma once

#include <yaml-cpp/yaml.h>

#include <exception>
#include <set>
#include <string>

#include <fmt/format.h>

#include "swarm/core/error.hpp"

namespace swarm::yaml {

// Reads one mapping, refusing unknown keys and reporting file:line:column.
class Fields {
 public:
  Fields(const YAML::Node& node, std::string source, std::string path)
      : node_(node), source_(std::move(source)), path_(std::move(path)) {
    if (!node_.IsMap()) fail(node_, "must be a mapping");
  }
  Fields(const Fields&) = delete;
  Fields& operator=(const Fields&) = delete;
  ~Fields() noexcept(false) {
    if (std::uncaught_exceptions()) return;
    for (const auto& kv : node_) {
      auto k = kv.first.as<std::string>();
      if (!used_.count(k)) fail(kv.first, fmt::format("unknown field '{}'", k), k);
    }
  }
  double number(const std::string& key, double lo, double hi) {
    auto n = get(key);
    double v = 0;
    try {
      v = n.as<double>();
    } catch (const YAML::Exception&) {
      fail(n, "must be a number", key);
    }
    if (!(v >= lo && v <= hi)) fail(n, fmt::format("{} is out of range [{}, {}]", v, lo, hi), key);
    return v;
  }
  int integer(const std::string& key, int lo, int hi) {
    auto n = get(key);
    int v = 0;
    try {
      v = n.as<int>();
    } catch (const YAML::Exception&) {
      fail(n, "must be an integer", key);
    }
    if (v < lo || v > hi) fail(n, fmt::format("{} is out of range [{}, {}]", v, lo, hi), key);
    return v;
  }
  std::string text(const std::string& key) { return get(key).as<std::string>(); }
  bool has(const std::string& key) const { return static_cast<bool>(node_[key]); }
  YAML::Node get(const std::string& key) {
    used_.insert(key);
    auto n = node_[key];
    if (!n) fail(node_, fmt::format("missing field '{}'", key), key);
    return n;
  }
  Fields sub(const std::string& key) { return Fields(get(key), source_, join(key)); }
  std::string join(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
  [[noreturn]] void fail(const YAML::Node& n, const std::string& what, const std::string& key = {}) const {
    auto m = n.Mark();
    std::string where = m.line >= 0 ? fmt::format("{}:{}:{}", source_, m.line + 1, m.column + 1) : source_;
    std::string field = key.empty() ? path_ : join(key);
    throw Error(fmt::format("{}: {}{}", where, field.empty() ? "" : "field '" + field + "': ", what));
  }
  const std::string& source() const { return source_; }

 private:
  YAML::Node node_;
  std::string source_, path_;
  std::set<std::string> used_;
};

}  // namespace swarm::yaml
