#include "swarm/core/yaml.hpp"

#include <exception>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include <fmt/format.h>

#include "swarm/core/error.hpp"

namespace swarm::yaml {
namespace {

std::string mark_of(const std::string& source, const YAML::Mark& m) {
  return m.line >= 0 ? fmt::format("{}:{}:{}", source, m.line + 1, m.column + 1) : source;
}

// "a, b or c"
std::string one_of(const std::vector<std::string>& names) {
  std::string out;
  for (std::size_t i = 0; i < names.size(); ++i)
    out += (i == 0 ? "" : i + 1 == names.size() ? " or " : ", ") + names[i];
  return out;
}

// The value as written, for "got '...'" in errors.
std::string shown(const YAML::Node& n) { return n.IsScalar() ? fmt::format(", got '{}'", n.Scalar()) : ""; }

template <class T>
T convert(const Value& v, const char* what) {
  if (!v.node().IsScalar()) v.fail(fmt::format("must be {}", what));
  try {
    return v.node().as<T>();
  } catch (const YAML::Exception&) {
    v.fail(fmt::format("must be {}{}", what, shown(v.node())));
  }
}

}  // namespace

YAML::Node parse(const std::string& text, const std::string& source) {
  try {
    return YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw Error(fmt::format("{}: malformed YAML: {}", mark_of(source, e.mark), e.msg));
  }
}

YAML::Node load_file(const std::string& path, const std::string& what) {
  std::ifstream in(path);
  std::error_code ec;  // (a name too long for the system is an error code, not an exception)
  if (!in || !std::filesystem::is_regular_file(path, ec)) throw Error(fmt::format("{} {}: cannot open the file", what, path));
  std::stringstream ss;
  ss << in.rdbuf();
  return parse(ss.str(), path);
}

Value::Value(YAML::Node node, std::string source, std::string path)
    : node_(std::move(node)), source_(std::move(source)), path_(std::move(path)) {}

std::string Value::where() const { return mark_of(source_, node_.Mark()); }

void Value::fail(const std::string& why) const {
  throw Error(path_.empty() ? fmt::format("{}: {}", where(), why)
                            : fmt::format("{}: field '{}': {}", where(), path_, why));
}

double Value::number(double lo, double hi) const {
  auto v = convert<double>(*this, "a number");
  if (!(v >= lo && v <= hi)) fail(fmt::format("{} is out of range [{}, {}]", v, lo, hi));
  return v;
}

std::int64_t Value::integer(std::int64_t lo, std::int64_t hi) const {
  auto v = convert<std::int64_t>(*this, "an integer");
  if (v < lo || v > hi) {
    if (hi >= std::numeric_limits<int>::max()) fail(fmt::format("must be at least {}, got {}", lo, v));
    fail(fmt::format("{} is out of range [{}, {}]", v, lo, hi));
  }
  return v;
}

bool Value::boolean() const { return convert<bool>(*this, "true or false"); }

std::string Value::text() const {
  if (!node_.IsScalar()) fail("must be a single value");
  return node_.Scalar();
}

std::vector<Value> Value::items(std::string_view what, std::size_t min_size) const {
  if (!node_.IsSequence() || node_.size() < min_size) fail(fmt::format("must be {}", what));
  std::vector<Value> out;
  for (std::size_t i = 0; i < node_.size(); ++i) out.emplace_back(node_[i], source_, fmt::format("{}[{}]", path_, i));
  return out;
}

std::vector<double> Value::numbers(std::size_t count, double lo, double hi) const {
  auto what = count ? fmt::format("a list of {} numbers", count) : std::string("a list of numbers");
  if (count && node_.IsSequence() && node_.size() != count) fail(fmt::format("must be {}", what));
  std::vector<double> out;
  for (const auto& item : items(what)) out.push_back(item.number(lo, hi));
  return out;
}

Fields Value::fields(std::string_view like) const { return Fields(node_, source_, path_, like); }

Fields::Fields(const YAML::Node& node, std::string source, std::string path, std::string_view like)
    : node_(node), source_(std::move(source)), path_(std::move(path)), unwinding_at_start_(std::uncaught_exceptions()) {
  if (!node_.IsMap())
    fail(fmt::format("must be a {}mapping{}{}", path_.empty() ? "YAML " : "", like.empty() ? "" : " like ", like));
}

Fields::~Fields() noexcept(false) {
  if (!check_unknown_ || std::uncaught_exceptions() > unwinding_at_start_) return;
  finish();
}

void Fields::finish() {
  if (!check_unknown_) return;
  check_unknown_ = false;
  for (const auto& kv : node_) {
    if (!kv.first.IsScalar()) Value(kv.first, source_, path_).fail("a key must be a single value");
    auto key = kv.first.Scalar();
    if (known_.count(key)) continue;
    std::string list;
    for (const auto& k : known_) list += (list.empty() ? "" : ", ") + k;
    Value(kv.first, source_, join(key)).fail(fmt::format("unknown field (known: {})", list));
  }
}

bool Fields::has(const std::string& key) {
  known_.insert(key);
  const YAML::Node& map = node_;  // the const look-up never adds the key
  return static_cast<bool>(map[key]);
}

std::optional<Value> Fields::find(const std::string& key) {
  if (!has(key)) return std::nullopt;
  const YAML::Node& map = node_;
  return Value(map[key], source_, join(key));
}

Value Fields::get(const std::string& key) {
  auto v = find(key);
  if (!v) Value(node_, source_, join(key)).fail("missing");
  return *v;
}

double Fields::number_or(const std::string& key, double fallback, double lo, double hi) {
  auto v = find(key);
  return v ? v->number(lo, hi) : fallback;
}

int Fields::integer_or(const std::string& key, int fallback, int lo, int hi) {
  return static_cast<int>(integer64_or(key, fallback, lo, hi));
}

std::int64_t Fields::integer64_or(const std::string& key, std::int64_t fallback, std::int64_t lo, std::int64_t hi) {
  auto v = find(key);
  return v ? v->integer(lo, hi) : fallback;
}

bool Fields::boolean_or(const std::string& key, bool fallback) {
  auto v = find(key);
  return v ? v->boolean() : fallback;
}

std::string Fields::text_or(const std::string& key, const std::string& fallback) {
  auto v = find(key);
  return v ? v->text() : fallback;
}

std::size_t Fields::choice(const std::string& key, const std::vector<std::string>& names) {
  if (!has(key)) Value(node_, source_, join(key)).fail(fmt::format("missing ({})", one_of(names)));
  auto v = get(key);
  auto t = v.text();
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i] == t) return i;
  v.fail(fmt::format("expected {}, got '{}'", one_of(names), t));
}

}  // namespace swarm::yaml
