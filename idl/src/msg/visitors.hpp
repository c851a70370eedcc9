// Visitors over the message field lists, beyond the CDR codec: key hash, size bound,
// YAML text and IDL text. Private to the idl library (instantiated in type_support.cpp).
#pragma once

#include <cstdio>
#include <set>
#include <sstream>

#include "swarm/msg/cdr.hpp"
#include "swarm/msg/type_support.hpp"

namespace swarm::msg::detail {

// Counts the @key fields of a type.
struct KeyCounter {
  int keys = 0;
  template <class T>
  void key(std::string_view, const T&) { ++keys; }
  template <class T>
  void field(std::string_view, const T&) {}
  template <class T>
  void field(std::string_view, const T&, Bound) {}
};

// Writes the key fields big-endian, aligned as XCDR1, into a 16-byte key hash.
struct KeyHasher {
  KeyHash hash{};
  std::size_t pos = 0;
  template <class T>
  void key(std::string_view, const T& v) {
    static_assert(std::is_arithmetic_v<T> || std::is_enum_v<T>, "keys are scalars here");
    auto w = cdr::detail::bswap(static_cast<cdr::detail::Wire<T>>(v));
    pos += (sizeof w - pos % sizeof w) % sizeof w;
    if (pos + sizeof w > hash.size()) std::abort();  // a key larger than 16 bytes: needs MD5
    std::memcpy(hash.data() + pos, &w, sizeof w);
    pos += sizeof w;
  }
  template <class T>
  void field(std::string_view, const T&) {}
  template <class T>
  void field(std::string_view, const T&, Bound) {}
};

// Upper bound of the encoded size: every string and sequence at its bound, plus the
// worst-case alignment padding after each variable-length part.
struct SizeBound {
  std::size_t size = 0;
  template <class T>
  void key(std::string_view n, const T& v) { field(n, v); }
  template <class T>
  void field(std::string_view, const T&) { add<T>(); }
  template <class T>
  void field(std::string_view, const T&, Bound b) {
    size += 4 + 3;
    if constexpr (std::is_same_v<T, std::string>) {
      size += b.max + 1 + 7;
    } else {
      using E = typename T::value_type;
      for (std::uint32_t i = 0; i < b.max; ++i) add<E>();
      size += 7;
    }
  }
  template <class T>
  void add() {
    if constexpr (is_std_array<T>::value) {
      for (std::size_t i = 0; i < std::tuple_size_v<T>; ++i) add<typename T::value_type>();
    } else if constexpr (Struct<T>) {
      T t{};
      T::fields(t, *this);
    } else {
      size += sizeof(cdr::detail::Wire<T>) + sizeof(cdr::detail::Wire<T>) - 1;
    }
  }
};

template <class T>
std::string scalar_text(const T& v) {
  if constexpr (std::is_enum_v<T>) {
    auto l = label(v);
    return l.empty() ? std::to_string(static_cast<std::uint32_t>(v)) : std::string(l);
  } else if constexpr (std::is_same_v<T, bool>) {
    return v ? "true" : "false";
  } else if constexpr (std::is_floating_point_v<T>) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.9g", static_cast<double>(v));
    return buf;
  } else {
    return std::to_string(+v);
  }
}

// YAML text, as ros2 topic echo prints it. Long numeric arrays stay on one line.
struct TextPrinter {
  std::string out;
  int indent = 0;
  static constexpr std::size_t kMaxBytesShown = 32;

  template <class T>
  void key(std::string_view n, const T& v) { field(n, v); }
  template <class T>
  void field(std::string_view n, const T& v, Bound) { field(n, v); }
  template <class T>
  void field(std::string_view n, const T& v) {
    out.append(static_cast<std::size_t>(indent), ' ').append(n).append(":");
    value(v);
  }
  template <class T>
  void value(const T& v) {
    if constexpr (std::is_same_v<T, std::string>) {
      out += " \"" + v + "\"\n";
    } else if constexpr (std::is_same_v<T, std::vector<std::uint8_t>>) {
      out += " [";
      for (std::size_t i = 0; i < v.size() && i < kMaxBytesShown; ++i)
        out += (i ? ", " : "") + std::to_string(v[i]);
      if (v.size() > kMaxBytesShown) out += ", ... (" + std::to_string(v.size()) + " bytes)";
      out += "]\n";
    } else if constexpr (is_vector<T>::value || is_std_array<T>::value) {
      using E = typename T::value_type;
      if constexpr (Struct<E>) {
        if (v.empty()) out += " []";
        out += "\n";
        for (const auto& e : v) {
          out.append(static_cast<std::size_t>(indent), ' ').append("-\n");
          indent += 2;
          E::fields(e, *this);
          indent -= 2;
        }
      } else {
        out += " [";
        for (std::size_t i = 0; i < v.size(); ++i) out += (i ? ", " : "") + scalar_text(v[i]);
        out += "]\n";
      }
    } else if constexpr (Struct<T>) {
      out += "\n";
      indent += 2;
      T::fields(v, *this);
      indent -= 2;
    } else {
      out += " " + scalar_text(v) + "\n";
    }
  }
};

template <class T>
std::string idl_scalar_name() {
  if constexpr (std::is_same_v<T, bool>) return "boolean";
  else if constexpr (std::is_same_v<T, std::uint8_t>) return "uint8";
  else if constexpr (std::is_same_v<T, std::int8_t>) return "int8";
  else if constexpr (std::is_same_v<T, std::uint16_t>) return "uint16";
  else if constexpr (std::is_same_v<T, std::int16_t>) return "int16";
  else if constexpr (std::is_same_v<T, std::uint32_t>) return "uint32";
  else if constexpr (std::is_same_v<T, std::int32_t>) return "int32";
  else if constexpr (std::is_same_v<T, std::uint64_t>) return "uint64";
  else if constexpr (std::is_same_v<T, std::int64_t>) return "int64";
  else if constexpr (std::is_same_v<T, float>) return "float";
  else if constexpr (std::is_same_v<T, double>) return "double";
  else static_assert(sizeof(T) == 0, "no IDL name for this type");
}

inline std::string_view unscoped(std::string_view scoped) {
  auto p = scoped.rfind("::");
  return p == std::string_view::npos ? scoped : scoped.substr(p + 2);
}

// Emits the IDL of a struct and of every struct and enum it depends on, dependencies first,
// each once, inside `module swarm_idl { ... };`. The text is what the drift test compares
// with idl/msg/*.idl, and what a recording stores as the channel's schema.
struct IdlEmitter {
  std::set<std::string> done;
  std::string defs;

  struct Members {
    IdlEmitter& e;
    std::string body;
    template <class T>
    void key(std::string_view n, const T& v) { member(n, v, "@key "); }
    template <class T>
    void field(std::string_view n, const T& v) { member(n, v, ""); }
    template <class T>
    void field(std::string_view n, const T&, Bound b) {
      if constexpr (std::is_same_v<T, std::string>) {
        line("", "string<" + std::to_string(b.max) + ">", n, "");
      } else {
        using E = typename T::value_type;
        // A byte blob is a sequence of octet (IDL's byte type); a lone small number is uint8.
        std::string element = std::is_same_v<E, std::uint8_t> ? "octet" : e.type_name<E>();
        line("", "sequence<" + element + ", " + std::to_string(b.max) + ">", n, "");
      }
    }
    template <class T>
    void member(std::string_view n, const T&, const char* prefix) {
      if constexpr (is_std_array<T>::value) {
        line(prefix, e.type_name<typename T::value_type>(), n,
             "[" + std::to_string(std::tuple_size_v<T>) + "]");
      } else {
        line(prefix, e.type_name<T>(), n, "");
      }
    }
    void line(const char* prefix, const std::string& type, std::string_view n,
              const std::string& dims) {
      body += "    " + std::string(prefix) + type + " " + std::string(n) + dims + ";\n";
    }
  };

  template <class T>
  std::string type_name() {
    if constexpr (Struct<T>) {
      emit<T>();
      return std::string(unscoped(T::idl_name));
    } else if constexpr (std::is_enum_v<T>) {
      auto names = labels(T{});
      std::string name(idl_name(T{}));
      if (done.insert(name).second) {
        defs += "  enum " + name + " {";
        for (std::size_t i = 0; i < names.size(); ++i)
          defs += std::string(i ? "," : "") + " " + std::string(names[i]);
        defs += " };\n";
      }
      return name;
    } else {
      return idl_scalar_name<T>();
    }
  }
  template <class T>
  void emit() {
    std::string name(unscoped(T::idl_name));
    if (done.count(name)) return;
    Members m{*this, {}};
    T t{};
    T::fields(t, m);
    if (!done.insert(name).second) return;
    defs += "  @final struct " + name + " {\n" + m.body + "  };\n";
  }
};

}  // namespace swarm::msg::detail
