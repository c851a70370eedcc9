// Test helper: fills every field of a message with a distinct, non-default value, so a
// round trip that loses, swaps or truncates any field shows up.
#pragma once

#include <string>

#include "swarm/msg/fields.hpp"

namespace swarm::test {

struct Filler {
  unsigned counter = 1;
  std::size_t max_elements = 3;

  template <class T>
  void key(std::string_view n, T& v) { field(n, v); }
  template <class T>
  void field(std::string_view, T& v) { fill(v); }
  template <class T>
  void field(std::string_view, T& v, msg::Bound b) {
    if constexpr (std::is_same_v<T, std::string>) {
      v = "s" + std::to_string(counter++);
      if (v.size() > b.max) v.resize(b.max);
    } else if constexpr (std::is_same_v<T, std::vector<std::uint8_t>>) {
      v.resize(std::min<std::size_t>(b.max, 1000));
      for (auto& x : v) x = static_cast<std::uint8_t>(counter++);
    } else {
      v.resize(std::min<std::size_t>(b.max, max_elements));
      for (auto& e : v) fill(e);
    }
  }
  template <class T>
  void fill(T& v) {
    if constexpr (msg::is_std_array<T>::value) {
      for (auto& e : v) fill(e);
    } else if constexpr (msg::Struct<T>) {
      T::fields(v, *this);
    } else if constexpr (std::is_enum_v<T>) {
      auto n = labels(T{}).size();
      v = static_cast<T>(1 + counter++ % (n - 1));  // never the default (0)
    } else if constexpr (std::is_same_v<T, bool>) {
      v = true;
    } else if constexpr (std::is_floating_point_v<T>) {
      v = static_cast<T>(counter++) + static_cast<T>(0.25);
    } else {
      v = static_cast<T>(counter++);
    }
  }
};

template <class T>
T filled(unsigned seed = 1) {
  T msg{};
  Filler f{seed};
  T::fields(msg, f);
  return msg;
}

// Calls f.template operator()<T>() for each type in a std::tuple.
template <class Tuple, class F>
void for_each_type(F&& f) {
  [&]<std::size_t... I>(std::index_sequence<I...>) {
    (f.template operator()<std::tuple_element_t<I, Tuple>>(), ...);
  }(std::make_index_sequence<std::tuple_size_v<Tuple>>{});
}

}  // namespace swarm::test
