// The one YAML reader: each getter's errors name file:line:col and the field; unknown keys,
// wrong types, a file that cannot be opened and malformed YAML are refused with a message.
#include <gtest/gtest.h>

#include <fstream>

#include "support/errors.hpp"
#include "support/temp_files.hpp"
#include "swarm/core/yaml.hpp"

namespace swarm::yaml {
namespace {

// Reads `text` as file "f.yaml" with `read`, and lets the Fields check unknown keys.
template <class F>
void read(const std::string& text, F&& f) {
  Fields top(parse(text, "f.yaml"), "f.yaml");
  f(top);
}

TEST(Yaml, NumbersWithRange) {
  double v = 0;
  read("a: 2.5\n", [&](Fields& f) { v = f.number("a", 0, 10); });
  EXPECT_DOUBLE_EQ(v, 2.5);
  EXPECT_ERROR_HAS(read("x: 1\na: 12\n", [](Fields& f) { f.has("x"); f.number("a", 0, 10); }),
                   "f.yaml:2:4: field 'a': 12 is out of range [0, 10]");
  EXPECT_ERROR_HAS(read("a: fast\n", [](Fields& f) { f.number("a", 0, 10); }), "f.yaml:1:4: field 'a': must be a number, got 'fast'");
  EXPECT_ERROR_HAS(read("a: [1, 2]\n", [](Fields& f) { f.number("a", 0, 10); }), "f.yaml:1:4: field 'a': must be a number");
  EXPECT_ERROR_HAS(read("b: 1\n", [](Fields& f) { f.has("b"); f.number("a", 0, 10); }), "f.yaml:1:1: field 'a': missing");
}

TEST(Yaml, IntegersWithRange) {
  int v = 0;
  read("n: 7\n", [&](Fields& f) { v = f.integer("n", 1, 10); });
  EXPECT_EQ(v, 7);
  EXPECT_ERROR_HAS(read("n: 0\n", [](Fields& f) { f.integer("n", 1, 10); }), "f.yaml:1:4: field 'n': 0 is out of range [1, 10]");
  EXPECT_ERROR_HAS(read("n: 1.5\n", [](Fields& f) { f.integer("n", 1, 10); }), "f.yaml:1:4: field 'n': must be an integer, got '1.5'");
  EXPECT_ERROR_HAS(read("n: -3\n", [](Fields& f) { f.integer64_or("n", 1, 0, INT64_MAX); }),
                   "f.yaml:1:4: field 'n': must be at least 0, got -3");
  EXPECT_ERROR_HAS(read("n: 3000000000\n", [](Fields& f) { f.integer("n", 1, 10); }), "3000000000 is out of range [1, 10]");
}

TEST(Yaml, Booleans) {
  bool v = false;
  read("b: true\n", [&](Fields& f) { v = f.boolean("b"); });
  EXPECT_TRUE(v);
  EXPECT_ERROR_HAS(read("b: maybe\n", [](Fields& f) { f.boolean("b"); }), "f.yaml:1:4: field 'b': must be true or false, got 'maybe'");
}

TEST(Yaml, TextIsAScalar) {
  std::string v;
  read("name: red\n", [&](Fields& f) { v = f.text("name"); });
  EXPECT_EQ(v, "red");
  // Not an uncaught YAML::TypedBadConversion: the field and where it is.
  EXPECT_ERROR_HAS(read("name: [1, 2]\n", [](Fields& f) { f.text("name"); }), "f.yaml:1:7: field 'name': must be a single value");
  EXPECT_ERROR_HAS(read("name: {a: 1}\n", [](Fields& f) { f.text("name"); }), "f.yaml:1:7: field 'name': must be a single value");
}

TEST(Yaml, OptionalFieldsTakeTheirDefault) {
  read("a: 3\n", [](Fields& f) {
    EXPECT_DOUBLE_EQ(f.number_or("a", 1, 0, 10), 3);
    EXPECT_DOUBLE_EQ(f.number_or("z", 1, 0, 10), 1);
    EXPECT_EQ(f.integer_or("n", 4, 0, 10), 4);
    EXPECT_EQ(f.integer64_or("m", 5, 0, 10), 5);
    EXPECT_TRUE(f.boolean_or("b", true));
    EXPECT_EQ(f.text_or("t", "x"), "x");
    EXPECT_FALSE(f.find("q").has_value());
  });
  EXPECT_ERROR_HAS(read("n: 11\n", [](Fields& f) { f.integer_or("n", 4, 0, 10); }), "f.yaml:1:4: field 'n': 11 is out of range [0, 10]");
}

TEST(Yaml, SubMappingsNameTheirPath) {
  double v = 0;
  read("ppo:\n  clip: 0.2\n", [&](Fields& f) { v = f.sub("ppo").number("clip", 0, 1); });
  EXPECT_DOUBLE_EQ(v, 0.2);
  EXPECT_ERROR_HAS(read("ppo:\n  clip: 2\n", [](Fields& f) { f.sub("ppo").number("clip", 0, 1); }),
                   "f.yaml:2:9: field 'ppo.clip': 2 is out of range [0, 1]");
  EXPECT_ERROR_HAS(read("ppo: 3\n", [](Fields& f) { f.sub("ppo"); }), "f.yaml:1:6: field 'ppo': must be a mapping");
  EXPECT_ERROR_HAS(read("red: fsm\n", [](Fields& f) { f.sub("red", "{decider: fsm}"); }),
                   "f.yaml:1:6: field 'red': must be a mapping like {decider: fsm}");
  EXPECT_ERROR_HAS(Fields(parse("- 1\n", "f.yaml"), "f.yaml"), "f.yaml:1:1: must be a YAML mapping");
}

TEST(Yaml, UnknownKeysAreRefused) {
  EXPECT_ERROR_HAS(read("ppo:\n  clip: 0.2\n  gama: 1\n", [](Fields& f) {
                     auto p = f.sub("ppo");
                     p.number_or("clip", 0, 0, 1);
                     p.number_or("gamma", 0, 0, 1);
                   }),
                   "f.yaml:3:3: field 'ppo.gama': unknown field (known: clip, gamma)");
  EXPECT_ERROR_HAS(read("a: 1\nb: 2\n", [](Fields& f) { f.number("a", 0, 10); }), "f.yaml:2:1: field 'b': unknown field (known: a)");
  EXPECT_ERROR_HAS(read("[a, b]: 1\n", [](Fields&) {}), "f.yaml:1:1: a key must be a single value");
  // An error already on its way is the one reported, not the unknown key.
  EXPECT_ERROR_HAS(read("a: 1\nb: 2\n", [](Fields& f) { f.number("a", 5, 10); }), "field 'a': 1 is out of range");
}

TEST(Yaml, ChoicesFromNames) {
  enum class Kind { loopback, lan };
  Kind k = Kind::loopback;
  read("kind: lan\n", [&](Fields& f) { k = f.choice<Kind>("kind", {{"loopback", Kind::loopback}, {"lan", Kind::lan}}); });
  EXPECT_EQ(k, Kind::lan);
  read("x: 1\n", [&](Fields& f) {
    f.has("x");
    k = f.choice_or<Kind>("kind", Kind::loopback, {{"loopback", Kind::loopback}, {"lan", Kind::lan}});
  });
  EXPECT_EQ(k, Kind::loopback);
  read("b: cyclone\n", [&](Fields& f) { EXPECT_EQ(f.choice_or("b", "fast", {"fast", "cyclone"}), "cyclone"); });
  EXPECT_ERROR_HAS(read("d: smoke\n", [](Fields& f) { f.choice("d", {"multicast", "peers", "server"}); }),
                   "f.yaml:1:4: field 'd': expected multicast, peers or server, got 'smoke'");
}

TEST(Yaml, Lists) {
  std::vector<double> xs;
  std::vector<std::string> names;
  read("p: [1, 2, 3]\nn: [a, b]\n", [&](Fields& f) {
    xs = f.get("p").numbers(3, 0, 10);
    for (const auto& v : f.get("n").items("a list of names", 1)) names.push_back(v.text());
  });
  EXPECT_EQ(xs, (std::vector<double>{1, 2, 3}));
  EXPECT_EQ(names, (std::vector<std::string>{"a", "b"}));
  EXPECT_ERROR_HAS(read("p: [1, 2]\n", [](Fields& f) { f.get("p").numbers(3, 0, 10); }),
                   "f.yaml:1:4: field 'p': must be a list of 3 numbers");
  EXPECT_ERROR_HAS(read("p: [1, x, 3]\n", [](Fields& f) { f.get("p").numbers(3, 0, 10); }),
                   "f.yaml:1:8: field 'p[1]': must be a number, got 'x'");
  EXPECT_ERROR_HAS(read("p: 4\n", [](Fields& f) { f.get("p").numbers(0, 0, 10); }), "field 'p': must be a list of numbers");
  EXPECT_ERROR_HAS(read("n: []\n", [](Fields& f) { f.get("n").items("a list of names", 1); }), "field 'n': must be a list of names");
  EXPECT_ERROR_HAS(read("h:\n  - {name: a, port: 1}\n", [](Fields& f) {
                     for (const auto& h : f.get("h").items()) h.fields().text("name");
                   }),
                   "f.yaml:2:15: field 'h[0].port': unknown field (known: name)");
}

TEST(Yaml, FilesAndMalformedText) {
  EXPECT_ERROR_HAS(load_file("/nonexistent/m.yaml", "manifest"), "manifest /nonexistent/m.yaml: cannot open the file");
  EXPECT_ERROR_HAS(parse("kind: [lan\n", "x.yaml"), "x.yaml:2:1: malformed YAML");
  test::TempDir d;
  std::ofstream(d.file("g.yaml")) << "a: 1\n";
  EXPECT_EQ(load_file(d.file("g.yaml"), "config")["a"].as<int>(), 1);
  std::ofstream(d.file("b.yaml")) << "a: 1\n  b: [\n";
  EXPECT_ERROR_HAS(load_file(d.file("b.yaml"), "config"), d.file("b.yaml") + ":2:4: malformed YAML");
  EXPECT_ERROR_HAS(load_file(d.path().string(), "config"), "cannot open the file");  // a folder
}

}  // namespace
}  // namespace swarm::yaml
