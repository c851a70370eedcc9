// The one place where the codec and the other visitors are instantiated for every type.
#include "swarm/msg/type_support.hpp"

#include "swarm/msg/messages.hpp"
#include "visitors.hpp"

namespace swarm::msg {
namespace {

template <class T>
int key_count() {
  detail::KeyCounter counter;
  T probe{};
  T::fields(probe, counter);
  return counter.keys;
}

template <class T>
TypeSupport make_support() {
  TypeSupport s;
  s.name = T::idl_name;
  T probe{};
  s.keyed = key_count<T>() > 0;
  detail::KeyHasher kh;
  T::fields(probe, kh);
  s.key_bytes = static_cast<std::uint32_t>(kh.pos);
  detail::SizeBound sb;
  sb.add<T>();
  s.max_cdr_bytes = static_cast<std::uint32_t>(sb.size + cdr::kHeaderSize);
  s.encode = [](const void* m, std::vector<std::uint8_t>& out) {
    return cdr::encode(*static_cast<const T*>(m), out);
  };
  s.decode = [](std::span<const std::uint8_t> in, void* m) {
    return cdr::decode(in, *static_cast<T*>(m));
  };
  s.key_hash = [](std::span<const std::uint8_t> in, KeyHash& out) -> std::string {
    static const int keys = key_count<T>();  // once: this runs for every sample written or read
    out = {};
    if (keys == 0) return {};
    T t{};
    cdr::Reader r(in);
    r.stop_after_keys(keys);
    T::fields(t, r);
    if (!r.error().empty()) return r.error();
    detail::KeyHasher h;
    T::fields(t, h);
    out = h.hash;
    return {};
  };
  s.to_text = [](const void* m) {
    detail::TextPrinter p;
    T::fields(*static_cast<const T*>(m), p);
    return p.out;
  };
  s.idl = [] {
    detail::IdlEmitter e;
    e.emit<T>();
    return "module swarm_idl {\n" + e.defs + "};\n";
  };
  s.create = [] { return static_cast<void*>(new T{}); };
  s.destroy = [](void* m) { delete static_cast<T*>(m); };
  return s;
}

template <class Tuple>
struct Table;
template <class... T>
struct Table<std::tuple<T...>> {
  static std::span<const TypeSupport* const> all() {
    static const std::array<const TypeSupport*, sizeof...(T)> table{&type_support<T>()...};
    return table;
  }
};

}  // namespace

template <class T>
const TypeSupport& type_support() {
  static const TypeSupport support = make_support<T>();
  return support;
}

#define SWARM_TYPE_SUPPORT(T) template const TypeSupport& type_support<T>();
SWARM_TYPE_SUPPORT(VehiclePose)
SWARM_TYPE_SUPPORT(Detections)
SWARM_TYPE_SUPPORT(VelocityCommand)
SWARM_TYPE_SUPPORT(FireCommand)
SWARM_TYPE_SUPPORT(AgentState)
SWARM_TYPE_SUPPORT(TeamStates)
SWARM_TYPE_SUPPORT(Observation)
SWARM_TYPE_SUPPORT(TeamSignal)
SWARM_TYPE_SUPPORT(TransitionMatrix)
SWARM_TYPE_SUPPORT(MatchStatus)
SWARM_TYPE_SUPPORT(CombatEvent)
SWARM_TYPE_SUPPORT(SimClock)
SWARM_TYPE_SUPPORT(CameraFrame)
SWARM_TYPE_SUPPORT(ModelChunk)
SWARM_TYPE_SUPPORT(WorkerStatus)
SWARM_TYPE_SUPPORT(RolloutOrder)
SWARM_TYPE_SUPPORT(Trajectory)
#undef SWARM_TYPE_SUPPORT

std::span<const TypeSupport* const> all_types() { return Table<AllMessages>::all(); }

const TypeSupport* find_type(std::string_view name) {
  for (const auto* t : all_types())
    if (t->name == name) return t;
  return nullptr;
}

std::string_view idl_hash() { return SWARM_IDL_HASH; }

}  // namespace swarm::msg
