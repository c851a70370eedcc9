// The one YAML reader of every config file: open and parse, typed fields with their range,
// unknown keys refused. Every error is a swarm::Error "file:line:col: field 'a.b': reason"
// (no line:col where the node has none). Not thread-safe per object; allocates.
#pragma once

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "swarm/core/limits.hpp"

namespace swarm::yaml {

class Fields;

// `text` parsed; `source` names it in errors ("source:line:col: malformed YAML: ...").
YAML::Node parse(const std::string& text, const std::string& source);
// The file parsed; `what` names it when it cannot be opened ("manifest PATH: cannot open the file").
YAML::Node load_file(const std::string& path, const std::string& what);

// One node and its field path ("hosts[1].run[0]"), read as a typed value.
class Value {
 public:
  Value(YAML::Node node, std::string source, std::string path);

  double number(double lo, double hi) const;
  std::int64_t integer(std::int64_t lo, std::int64_t hi) const;
  bool boolean() const;
  std::string text() const;  // a scalar; a list or mapping is refused
  // A list; `what` says what it must be in the error ("a list of IPv4 addresses").
  std::vector<Value> items(std::string_view what = "a list", std::size_t min_size = 0) const;
  // A list of `count` numbers in [lo, hi] (any length when count is 0).
  std::vector<double> numbers(std::size_t count, double lo, double hi) const;
  // A mapping; `like` is an example for the error ("{decider: fsm}").
  Fields fields(std::string_view like = {}) const;

  // "source:line:col" of the node, or "source" when it has no mark.
  std::string where() const;
  [[noreturn]] void fail(const std::string& why) const;
  const YAML::Node& node() const { return node_; }
  const std::string& path() const { return path_; }
  const std::string& source() const { return source_; }

 private:
  YAML::Node node_;
  std::string source_, path_;
};

// One mapping: each key asked for becomes known; at destruction (or at finish()) a key never
// asked for is refused ("field 'ppo.gama': unknown field (known: ...)"), unless an exception
// is unwinding. A function that returns a value built from its Fields calls finish() first:
// a destructor that throws after the return value is made leaks that value (CWG 2176; GCC 12
// and clang 14 do not destroy it; the fuzzers' leak checker found it).
class Fields {
 public:
  Fields(const YAML::Node& node, std::string source, std::string path = {}, std::string_view like = {});
  Fields(const Fields&) = delete;
  Fields& operator=(const Fields&) = delete;
  ~Fields() noexcept(false);
  // Refuses the unknown keys now; the destructor then checks nothing.
  void finish();

  bool has(const std::string& key);  // marks the key known
  Value get(const std::string& key);  // "field 'a.b': missing" when absent
  std::optional<Value> find(const std::string& key);

  double number(const std::string& key, double lo, double hi) { return get(key).number(lo, hi); }
  int integer(const std::string& key, int lo, int hi) { return static_cast<int>(get(key).integer(lo, hi)); }
  bool boolean(const std::string& key) { return get(key).boolean(); }
  std::string text(const std::string& key) { return get(key).text(); }
  Fields sub(const std::string& key, std::string_view like = {}) { return get(key).fields(like); }

  // Optional fields: the fallback when the key is absent.
  double number_or(const std::string& key, double fallback, double lo, double hi);
  int integer_or(const std::string& key, int fallback, int lo, int hi);
  std::int64_t integer64_or(const std::string& key, std::int64_t fallback, std::int64_t lo, std::int64_t hi);
  bool boolean_or(const std::string& key, bool fallback);
  std::string text_or(const std::string& key, const std::string& fallback);
  // The same with a shared Range (swarm/core/limits.hpp): a value a flag can also set.
  double number_or(const std::string& key, double fallback, Range<double> r) { return number_or(key, fallback, r.lo, r.hi); }
  int integer_or(const std::string& key, int fallback, Range<int> r) { return integer_or(key, fallback, r.lo, r.hi); }
  std::int64_t integer64_or(const std::string& key, std::int64_t fallback, Range<std::int64_t> r) {
    return integer64_or(key, fallback, r.lo, r.hi);
  }
  int integer(const std::string& key, Range<int> r) { return integer(key, r.lo, r.hi); }

  // One of `names` ("field 'kind': expected loopback or lan, got 'wan'"): its index.
  std::size_t choice(const std::string& key, const std::vector<std::string>& names);
  std::string choice_or(const std::string& key, const std::string& fallback, const std::vector<std::string>& names) {
    return has(key) ? names[choice(key, names)] : fallback;
  }
  template <class T>
  T choice(const std::string& key, std::initializer_list<std::pair<std::string, T>> options) {
    std::vector<std::string> names;
    for (const auto& o : options) names.push_back(o.first);
    return std::data(options)[choice(key, names)].second;
  }
  template <class T>
  T choice_or(const std::string& key, T fallback, std::initializer_list<std::pair<std::string, T>> options) {
    return has(key) ? choice(key, options) : fallback;
  }

  // For files other tools write, which carry keys we do not read (OpenCV's calibration).
  void allow_unknown() { check_unknown_ = false; }

  // The mapping itself, for errors about it as a whole.
  Value self() const { return Value(node_, source_, path_); }
  [[noreturn]] void fail(const std::string& why) const { self().fail(why); }
  std::string join(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
  const std::string& source() const { return source_; }

 private:
  YAML::Node node_;
  std::string source_, path_;
  std::set<std::string> known_;
  int unwinding_at_start_;
  bool check_unknown_ = true;
};

}  // namespace swarm::yaml
