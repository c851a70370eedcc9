// Field reflection for the plain message structs: each struct lists its fields once, in
// IDL order, in a static `fields(self, visitor)`; serialisers, printers and checks are
// visitors. Header-only, no allocation here.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace swarm::msg {

// The bound of an IDL `string<N>` or `sequence<T, N>`.
struct Bound {
  std::uint32_t max;
};

// A message or nested struct: has `static void fields(Self&, Visitor&)`.
template <class T>
concept Struct = requires(T& t) {
  { T::idl_name } -> std::convertible_to<std::string_view>;
};

// An IDL enum: a scoped enum with 32-bit underlying type and a labels() function found by ADL.
template <class E>
concept Enum = std::is_enum_v<E> && requires(E e) {
  { labels(e) } -> std::convertible_to<std::span<const std::string_view>>;
};

template <class T>
struct is_vector : std::false_type {};
template <class T>
struct is_vector<std::vector<T>> : std::true_type {};
template <class T>
struct is_std_array : std::false_type {};
template <class T, std::size_t N>
struct is_std_array<std::array<T, N>> : std::true_type {};

// Name of an enumerator, or "" when the value is out of range.
template <Enum E>
std::string_view label(E e) {
  auto names = labels(e);
  auto i = static_cast<std::size_t>(e);
  return i < names.size() ? names[i] : std::string_view{};
}

}  // namespace swarm::msg
