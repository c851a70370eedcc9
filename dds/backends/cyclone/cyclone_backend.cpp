// Cyclone DDS 0.10 (C API) behind the backend seam. Samples cross as CDR bytes through a
// small custom sertype (as rmw_cyclonedds and cyclonedds-cxx do): Cyclone asks it for the
// serialised form and the key, and it hands back exactly the bytes our codec made. Type
// name, key and XCDR1 encoding are those of the IDL, so Fast DDS matches it.
// Network: each domain is created in code from the profile (dds_create_domain with an XML
// string), never from CYCLONEDDS_URI. Cyclone headers stay in this file.
#include <dds/dds.h>
#include <spdlog/spdlog.h>
#include <dds/ddsi/ddsi_serdata.h>
#include <dds/ddsi/ddsi_sertype.h>
#include <dds/ddsi/q_radmin.h>
#include <dds/ddsrt/md5.h>
#include <dds/ddsrt/mh3.h>

#include <cstdlib>
#include <algorithm>
#include <cstring>
#include <map>
#include <mutex>

#include <fmt/format.h>

#include "backend.hpp"
#include "cyclone_config.hpp"
#include "swarm/core/error.hpp"
#include "swarm/msg/cdr.hpp"

namespace swarm::dds::backend {
namespace {

// ---------- the sertype: a message type whose serialised form is our CDR bytes ----------

struct Sertype {
  ddsi_sertype c;  // first member: Cyclone sees only this
  const msg::TypeSupport* support;
};

struct Serdata {
  ddsi_serdata c;  // first member
  unsigned char* bytes;
  std::uint32_t size;  // header included
  msg::KeyHash key;
};

const msg::TypeSupport& support_of(const ddsi_sertype* t) {
  return *reinterpret_cast<const Sertype*>(t)->support;
}
Serdata* as_sd(ddsi_serdata* d) { return reinterpret_cast<Serdata*>(d); }
const Serdata* as_sd(const ddsi_serdata* d) { return reinterpret_cast<const Serdata*>(d); }

// The application-side sample of this sertype (used only if someone calls dds_write/take).
struct Bytes {
  unsigned char* data;
  std::uint32_t size;
};

std::uint32_t key_hash32(const msg::KeyHash& k) {
  std::uint32_t h = 2166136261u;
  for (auto b : k) h = (h ^ b) * 16777619u;
  return h;
}

Serdata* new_serdata(const ddsi_sertype* type, ddsi_serdata_kind kind, std::uint32_t size) {
  auto* sd = new Serdata;
  ddsi_serdata_init(&sd->c, type, kind);
  // Cyclone sends a payload padded to 4 bytes, reading the padding from our buffer: allocate
  // it and make it zeros (it read past a 33-byte sample's end: found by the asan preset). The
  // callers fill the first `size` bytes, so only the padding is cleared (not a camera frame).
  const std::size_t padded = std::max<std::size_t>(4, (static_cast<std::size_t>(size) + 3) / 4 * 4);
  sd->bytes = static_cast<unsigned char*>(std::malloc(padded));
  std::memset(sd->bytes + size, 0, padded - size);
  sd->size = size;
  sd->key = {};
  return sd;
}

void finish_key(Serdata* sd) {
  const auto& s = support_of(sd->c.type);
  // A sample whose key does not decode keeps a zero key: the layer above decodes it,
  // reports it as malformed and drops it, rather than Cyclone dropping it silently.
  if (s.keyed) s.key_hash({sd->bytes, sd->size}, sd->key);
  sd->c.hash = key_hash32(sd->key) ^ sd->c.type->serdata_basehash;
}

bool sd_eqkey(const ddsi_serdata* a, const ddsi_serdata* b) { return as_sd(a)->key == as_sd(b)->key; }
std::uint32_t sd_get_size(const ddsi_serdata* d) { return as_sd(d)->size; }

ddsi_serdata* sd_from_ser(const ddsi_sertype* type, ddsi_serdata_kind kind, const nn_rdata* frag,
                          std::size_t size) {
  auto* sd = new_serdata(type, kind, static_cast<std::uint32_t>(size));
  std::uint32_t off = 0;
  for (; frag; frag = frag->nextfrag) {
    if (frag->maxp1 <= off) continue;
    const unsigned char* payload = NN_RMSG_PAYLOADOFF(frag->rmsg, NN_RDATA_PAYLOAD_OFF(frag));
    std::uint32_t n = frag->maxp1 - off;
    if (off + n > size) n = static_cast<std::uint32_t>(size) - off;
    std::memcpy(sd->bytes + off, payload + (off - frag->min), n);
    off += n;
  }
  finish_key(sd);
  return &sd->c;
}

ddsi_serdata* sd_from_ser_iov(const ddsi_sertype* type, ddsi_serdata_kind kind, ddsrt_msg_iovlen_t niov,
                              const ddsrt_iovec_t* iov, std::size_t size) {
  auto* sd = new_serdata(type, kind, static_cast<std::uint32_t>(size));
  std::size_t off = 0;
  for (ddsrt_msg_iovlen_t i = 0; i < niov && off < size; ++i) {
    std::size_t n = std::min<std::size_t>(iov[i].iov_len, size - off);
    std::memcpy(sd->bytes + off, iov[i].iov_base, n);
    off += n;
  }
  finish_key(sd);
  return &sd->c;
}

ddsi_serdata* sd_from_keyhash(const ddsi_sertype* type, const ddsi_keyhash* kh) {
  auto* sd = new_serdata(type, SDK_KEY, 4);
  const unsigned char header[4] = {0, msg::cdr::kCdrLe, 0, 0};
  std::memcpy(sd->bytes, header, 4);
  std::memcpy(sd->key.data(), kh->value, 16);
  sd->c.hash = key_hash32(sd->key) ^ type->serdata_basehash;
  return &sd->c;
}

ddsi_serdata* sd_from_sample(const ddsi_sertype* type, ddsi_serdata_kind kind, const void* sample) {
  const auto* b = static_cast<const Bytes*>(sample);
  ddsrt_iovec_t iov{b->data, b->size};
  return sd_from_ser_iov(type, kind, 1, &iov, b->size);
}

void sd_to_ser(const ddsi_serdata* d, std::size_t off, std::size_t sz, void* buf) {
  std::memcpy(buf, as_sd(d)->bytes + off, sz);
}
ddsi_serdata* sd_to_ser_ref(const ddsi_serdata* d, std::size_t off, std::size_t sz, ddsrt_iovec_t* ref) {
  ref->iov_base = as_sd(d)->bytes + off;
  ref->iov_len = static_cast<ddsrt_iov_len_t>(sz);
  return ddsi_serdata_ref(d);
}
void sd_to_ser_unref(ddsi_serdata* d, const ddsrt_iovec_t*) { ddsi_serdata_unref(d); }

bool sd_to_sample(const ddsi_serdata* d, void* sample, void**, void*) {
  auto* b = static_cast<Bytes*>(sample);
  const auto* sd = as_sd(d);
  b->data = static_cast<unsigned char*>(std::realloc(b->data, sd->size ? sd->size : 1));
  std::memcpy(b->data, sd->bytes, sd->size);
  b->size = sd->size;
  return true;
}

ddsi_serdata* sd_to_untyped(const ddsi_serdata* d) {
  auto* sd = new_serdata(d->type, SDK_KEY, 4);
  std::memcpy(sd->bytes, as_sd(d)->bytes, std::min<std::uint32_t>(4, as_sd(d)->size));
  sd->key = as_sd(d)->key;
  sd->c.hash = d->hash;
  sd->c.type = nullptr;
  return &sd->c;
}

bool sd_untyped_to_sample(const ddsi_sertype*, const ddsi_serdata* d, void* sample, void** p, void* l) {
  return sd_to_sample(d, sample, p, l);
}

void sd_free(ddsi_serdata* d) {
  std::free(as_sd(d)->bytes);
  delete as_sd(d);
}

std::size_t sd_print(const ddsi_sertype* type, const ddsi_serdata* d, char* buf, std::size_t size) {
  int n = std::snprintf(buf, size, "%s (%u bytes)", type ? type->type_name : "?", as_sd(d)->size);
  return n < 0 ? 0 : static_cast<std::size_t>(n);
}

void sd_get_keyhash(const ddsi_serdata* d, ddsi_keyhash* buf, bool force_md5) {
  const auto* sd = as_sd(d);
  if (!force_md5) {
    std::memcpy(buf->value, sd->key.data(), 16);
    return;
  }
  // The RTPS rule: MD5 of the big-endian key stream.
  ddsrt_md5_state_t md5;
  ddsrt_md5_init(&md5);
  auto n = d->type ? support_of(d->type).key_bytes : 16u;
  ddsrt_md5_append(&md5, sd->key.data(), n);
  ddsrt_md5_finish(&md5, buf->value);
}

const ddsi_serdata_ops kSerdataOps = [] {
  ddsi_serdata_ops o{};
  o.eqkey = sd_eqkey;
  o.get_size = sd_get_size;
  o.from_ser = sd_from_ser;
  o.from_ser_iov = sd_from_ser_iov;
  o.from_keyhash = sd_from_keyhash;
  o.from_sample = sd_from_sample;
  o.to_ser = sd_to_ser;
  o.to_ser_ref = sd_to_ser_ref;
  o.to_ser_unref = sd_to_ser_unref;
  o.to_sample = sd_to_sample;
  o.to_untyped = sd_to_untyped;
  o.untyped_to_sample = sd_untyped_to_sample;
  o.free = sd_free;
  o.print = sd_print;
  o.get_keyhash = sd_get_keyhash;
  return o;
}();

void st_free(ddsi_sertype* tp) {
  ddsi_sertype_fini(tp);
  delete reinterpret_cast<Sertype*>(tp);
}
void st_zero_samples(const ddsi_sertype*, void* samples, std::size_t count) {
  std::memset(samples, 0, count * sizeof(Bytes));
}
void st_realloc_samples(void** ptrs, const ddsi_sertype*, void* old, std::size_t oldcount, std::size_t count) {
  auto* p = static_cast<Bytes*>(std::realloc(old, count * sizeof(Bytes)));
  if (count > oldcount) std::memset(p + oldcount, 0, (count - oldcount) * sizeof(Bytes));
  for (std::size_t i = 0; i < count; ++i) ptrs[i] = p + i;
}
void st_free_samples(const ddsi_sertype*, void** ptrs, std::size_t count, dds_free_op_t op) {
  if (count == 0) return;
  auto* p = static_cast<Bytes*>(ptrs[0]);
  for (std::size_t i = 0; i < count; ++i) {
    std::free(p[i].data);
    p[i].data = nullptr;
  }
  if (op & DDS_FREE_ALL_BIT) std::free(p);
}
bool st_equal(const ddsi_sertype* a, const ddsi_sertype* b) { return &support_of(a) == &support_of(b); }
std::uint32_t st_hash(const ddsi_sertype* tp) {
  auto name = support_of(tp).name;
  return ddsrt_mh3(name.data(), name.size(), 0);
}
std::size_t st_serialized_size(const ddsi_sertype*, const void* sample) {
  return static_cast<const Bytes*>(sample)->size;
}
bool st_serialize_into(const ddsi_sertype*, const void* sample, void* dst, std::size_t sz) {
  const auto* b = static_cast<const Bytes*>(sample);
  if (sz < b->size) return false;
  std::memcpy(dst, b->data, b->size);
  return true;
}

const ddsi_sertype_ops kSertypeOps = [] {
  ddsi_sertype_ops o{};
  o.version = ddsi_sertype_v0;
  o.free = st_free;
  o.zero_samples = st_zero_samples;
  o.realloc_samples = st_realloc_samples;
  o.free_samples = st_free_samples;
  o.equal = st_equal;
  o.hash = st_hash;
  o.get_serialized_size = st_serialized_size;
  o.serialize_into = st_serialize_into;
  return o;
}();

}  // namespace

namespace cyclone_config {
std::string domain_config(const ParticipantOptions& o) {
  const auto& p = o.network;
  if (!p.discovery_server.empty() || o.discovery_server)
    throw Error(fmt::format("network profile {} ({}): 'discovery: server' is a Fast DDS option; Cyclone DDS has no "
                            "discovery server (use multicast or peers, or --backend fast)",
                            p.name, p.source));
  std::string iface = p.kind == NetworkProfile::Kind::loopback ? "lo" : p.interface_name;
  bool multicast = p.kind == NetworkProfile::Kind::lan && p.multicast;
  std::string peers;
  if (p.kind == NetworkProfile::Kind::loopback) {
    peers = "<Peer Address=\"127.0.0.1\"/>";
  } else {
    for (const auto& a : p.peers) peers += fmt::format("<Peer Address=\"{}\"/>", a);
  }
  // On one host, reliable writers' periodic heartbeats every 1 s instead of Cyclone's 100 ms.
  // Without multicast every heartbeat goes to every matched reader, so discovery's built-in
  // writers heartbeat each pair of participants: at 101 participants (50v50) that storm took
  // the tev threads most of both cores, acknowledgements were dropped by full socket buffers
  // (1.5 M in a minute), which kept the heartbeats going: no match ever started (25 of 100
  // clock readers matched). With 1 s every run starts and keeps its 10 Hz (0 to 1,410 of
  // 19,900 commands late, the rest is the team state's own traffic); round trip and
  // throughput unchanged (README, Benchmarks). Loss on one host is only overload; a LAN, where a medium
  // loses packets and the repair time matters, keeps the vendor's 100 ms.
  const bool same_host = p.kind == NetworkProfile::Kind::loopback;
  // WriteBatch: every writer keeps what it writes in its packet until it is flushed (each
  // write() does; a burst, Writer::write_all, once at its end), so that a burst goes out in
  // few datagrams (what ddsperf does too).
  return fmt::format(
      "<CycloneDDS><Domain Id=\"any\">"
      "<General><Interfaces><NetworkInterface name=\"{}\"/></Interfaces>"
      "<AllowMulticast>{}</AllowMulticast></General>"
      "<Discovery><ParticipantIndex>auto</ParticipantIndex>"
      "<MaxAutoParticipantIndex>{}</MaxAutoParticipantIndex>"
      "{}</Discovery>"
      "<Internal><WriteBatch>true</WriteBatch>{}</Internal>"
      "<Tracing><Verbosity>warning</Verbosity><OutputFile>stderr</OutputFile></Tracing>"
      "</Domain></CycloneDDS>",
      iface, multicast ? "true" : "false", p.max_participants_per_host - 1,
      peers.empty() ? "" : "<Peers>" + peers + "</Peers>",
      same_host ? "<HeartbeatInterval>1 s</HeartbeatInterval>" : "");
}

void set_security(dds_qos_t* q, const SecurityFiles& f) {
#ifndef SWARM_CYCLONE_SECURITY_DIR
  (void)q;
  throw Error(fmt::format("--security {}: Cyclone DDS's security plugins were not found at build time", f.folder));
#else
  const std::string dir = SWARM_CYCLONE_SECURITY_DIR;
  auto uri = [](const std::string& path) { return "file:" + path; };
  const std::pair<const char*, std::string> props[] = {
      {"dds.sec.auth.library.path", dir + "/libdds_security_auth.so"},
      {"dds.sec.auth.library.init", "init_authentication"},
      {"dds.sec.auth.library.finalize", "finalize_authentication"},
      {"dds.sec.auth.identity_ca", uri(f.identity_ca)},
      {"dds.sec.auth.identity_certificate", uri(f.certificate)},
      {"dds.sec.auth.private_key", uri(f.private_key)},
      {"dds.sec.access.library.path", dir + "/libdds_security_ac.so"},
      {"dds.sec.access.library.init", "init_access_control"},
      {"dds.sec.access.library.finalize", "finalize_access_control"},
      {"dds.sec.access.permissions_ca", uri(f.permissions_ca)},
      {"dds.sec.access.governance", uri(f.governance)},
      {"dds.sec.access.permissions", uri(f.permissions)},
      {"dds.sec.crypto.library.path", dir + "/libdds_security_crypto.so"},
      {"dds.sec.crypto.library.init", "init_crypto"},
      {"dds.sec.crypto.library.finalize", "finalize_crypto"},
  };
  for (const auto& [k, v] : props) dds_qset_prop(q, k, v.c_str());
#endif
}

void set_qos(dds_qos_t* q, const Qos& s) {
  dds_qset_reliability(q, s.reliability == Qos::Reliability::reliable ? DDS_RELIABILITY_RELIABLE
                                                                      : DDS_RELIABILITY_BEST_EFFORT,
                       DDS_MSECS(100));
  dds_qset_durability(q, s.durability == Qos::Durability::transient_local ? DDS_DURABILITY_TRANSIENT_LOCAL
                                                                         : DDS_DURABILITY_VOLATILE);
  if (s.depth > 0) {
    dds_qset_history(q, DDS_HISTORY_KEEP_LAST, s.depth);
  } else {
    dds_qset_history(q, DDS_HISTORY_KEEP_ALL, DDS_LENGTH_UNLIMITED);
  }
  dds_qset_deadline(q, s.deadline_s > 0 ? static_cast<dds_duration_t>(s.deadline_s * 1e9) : DDS_INFINITY);
  dds_qset_liveliness(q, DDS_LIVELINESS_AUTOMATIC,
                      s.liveliness_lease_s > 0 ? static_cast<dds_duration_t>(s.liveliness_lease_s * 1e9)
                                               : DDS_INFINITY);
  // Fast CDR 1.0 speaks XCDR1 only: say so explicitly.
  dds_data_representation_id_t rep[] = {DDS_DATA_REPRESENTATION_XCDR1};
  dds_qset_data_representation(q, 1, rep);
}

}  // namespace cyclone_config

namespace {
using cyclone_config::domain_config;
using cyclone_config::set_qos;

// ---------- domains: one per domain id per process, configured from the profile ----------

struct DomainRegistry {
  struct Entry {
    dds_entity_t domain;
    std::string config;
    int users;
  };
  std::mutex m;
  std::map<int, Entry> domains;

  static DomainRegistry& get() {
    static DomainRegistry r;
    return r;
  }

  void acquire(int id, const std::string& config, const std::string& profile) {
    std::lock_guard lock(m);
    auto it = domains.find(id);
    if (it != domains.end()) {
      if (it->second.config != config)
        throw Error(fmt::format("Cyclone DDS: domain {} already runs in this process with another "
                                "network profile; one profile per domain per process (asked: '{}')",
                                id, profile));
      ++it->second.users;
      return;
    }
    dds_entity_t d = dds_create_domain(static_cast<dds_domainid_t>(id), config.c_str());
    if (d < 0)
      throw Error(fmt::format("Cyclone DDS could not create domain {} with network profile '{}': {}. "
                              "Refusing to start with another configuration",
                              id, profile, dds_strretcode(d)));
    domains.emplace(id, Entry{d, config, 1});
  }

  void release(int id) {
    std::lock_guard lock(m);
    auto it = domains.find(id);
    if (it == domains.end()) return;
    if (--it->second.users == 0) {
      dds_delete(it->second.domain);
      domains.erase(it);
    }
  }
};

// ---------- endpoints ----------

struct QosHolder {
  dds_qos_t* q = dds_create_qos();
  ~QosHolder() { dds_delete_qos(q); }
};

struct ListenerHolder {
  dds_listener_t* l;
  explicit ListenerHolder(void* arg) : l(dds_create_listener(arg)) {}
  ~ListenerHolder() { dds_delete_listener(l); }
};

Event ev(EventKind k, const std::string& topic, std::uint32_t total, std::int32_t change) {
  return Event{k, topic, static_cast<int>(total), change, {}, {}};
}

struct EndpointContext {
  std::string topic;
  Listener* listener;
};

class CycloneWriter final : public Writer {
 public:
  CycloneWriter(dds_entity_t pp, dds_entity_t topic, ddsi_sertype* st, const EndpointSpec& spec, Listener& l)
      : sertype_(st), ctx_{spec.topic, &l} {
    QosHolder pq;
    if (!spec.partition.empty()) dds_qset_partition1(pq.q, spec.partition.c_str());
    publisher_ = dds_create_publisher(pp, pq.q, nullptr);
    if (publisher_ < 0)
      throw Error(fmt::format("{}: Cyclone could not create a publisher: {}", spec.topic, dds_strretcode(publisher_)));
    QosHolder wq;
    set_qos(wq.q, spec.qos);
    ListenerHolder lh(&ctx_);
    dds_lset_publication_matched(lh.l, [](dds_entity_t, dds_publication_matched_status_t s, void* a) {
      auto* c = static_cast<EndpointContext*>(a);
      c->listener->on_event(ev(EventKind::publication_matched, c->topic, s.current_count, s.current_count_change));
    });
    dds_lset_offered_incompatible_qos(lh.l, [](dds_entity_t, dds_offered_incompatible_qos_status_t s, void* a) {
      auto* c = static_cast<EndpointContext*>(a);
      auto e = ev(EventKind::offered_incompatible_qos, c->topic, s.total_count, s.total_count_change);
      e.policy = policy_name(static_cast<int>(s.last_policy_id));
      c->listener->on_event(e);
    });
    dds_lset_offered_deadline_missed(lh.l, [](dds_entity_t, dds_offered_deadline_missed_status_t s, void* a) {
      auto* c = static_cast<EndpointContext*>(a);
      c->listener->on_event(ev(EventKind::offered_deadline_missed, c->topic, s.total_count, s.total_count_change));
    });
    dds_lset_liveliness_lost(lh.l, [](dds_entity_t, dds_liveliness_lost_status_t s, void* a) {
      auto* c = static_cast<EndpointContext*>(a);
      c->listener->on_event(ev(EventKind::liveliness_lost, c->topic, s.total_count, s.total_count_change));
    });
    writer_ = dds_create_writer(publisher_, topic, wq.q, lh.l);
    if (writer_ < 0) {
      dds_delete(publisher_);
      throw Error(fmt::format("{}: Cyclone could not create a writer (QoS {}): {}", spec.topic,
                              describe(spec.qos), dds_strretcode(writer_)));
    }
  }
  ~CycloneWriter() override { dds_delete(publisher_); }  // deletes the writer; waits for listeners

  // The domain batches writes (WriteBatch, see domain_config): a sample waits in the writer's
  // packet until dds_write_flush(), or until the packet is full. (One difference from an
  // unbatched write: a reader of the same domain in this process now gets the sample, its
  // listener run in this thread, before the packet leaves for remote readers; our processes'
  // local readers take microseconds.)
  std::string write(std::span<const std::uint8_t> cdr) override {
    auto why = write_held(cdr);
    dds_write_flush(writer_);
    return why;
  }
  std::string write_held(std::span<const std::uint8_t> cdr) override {
    ddsrt_iovec_t iov{const_cast<std::uint8_t*>(cdr.data()), static_cast<ddsrt_iov_len_t>(cdr.size())};
    ddsi_serdata* sd = sd_from_ser_iov(sertype_, SDK_DATA, 1, &iov, cdr.size());
    dds_return_t rc = dds_writecdr(writer_, sd);  // takes the reference
    if (rc < 0) return fmt::format("Cyclone: {}", dds_strretcode(rc));
    return {};
  }
  void flush() override { dds_write_flush(writer_); }
  bool wait_acknowledged(std::chrono::milliseconds timeout) override {
    return dds_wait_for_acks(writer_, DDS_MSECS(timeout.count())) == DDS_RETCODE_OK;
  }
  int matched() const override {
    dds_publication_matched_status_t s{};
    dds_get_publication_matched_status(writer_, &s);
    return static_cast<int>(s.current_count);
  }

 private:
  ddsi_sertype* sertype_;
  EndpointContext ctx_;
  dds_entity_t publisher_ = 0;
  dds_entity_t writer_ = 0;
};

class CycloneReader final : public Reader {
 public:
  CycloneReader(dds_entity_t pp, dds_entity_t topic, const EndpointSpec& spec, Listener& l)
      : ctx_{spec.topic, &l} {
    QosHolder sq;
    if (!spec.partition.empty()) dds_qset_partition1(sq.q, spec.partition.c_str());
    subscriber_ = dds_create_subscriber(pp, sq.q, nullptr);
    if (subscriber_ < 0)
      throw Error(fmt::format("{}: Cyclone could not create a subscriber: {}", spec.topic, dds_strretcode(subscriber_)));
    QosHolder rq;
    set_qos(rq.q, spec.qos);
    ListenerHolder lh(&ctx_);
    dds_lset_data_available(lh.l, [](dds_entity_t, void* a) {
      static_cast<EndpointContext*>(a)->listener->on_data_available();
    });
    dds_lset_subscription_matched(lh.l, [](dds_entity_t, dds_subscription_matched_status_t s, void* a) {
      auto* c = static_cast<EndpointContext*>(a);
      c->listener->on_event(ev(EventKind::subscription_matched, c->topic, s.current_count, s.current_count_change));
    });
    dds_lset_requested_incompatible_qos(lh.l, [](dds_entity_t, dds_requested_incompatible_qos_status_t s, void* a) {
      auto* c = static_cast<EndpointContext*>(a);
      auto e = ev(EventKind::requested_incompatible_qos, c->topic, s.total_count, s.total_count_change);
      e.policy = policy_name(static_cast<int>(s.last_policy_id));
      c->listener->on_event(e);
    });
    dds_lset_requested_deadline_missed(lh.l, [](dds_entity_t, dds_requested_deadline_missed_status_t s, void* a) {
      auto* c = static_cast<EndpointContext*>(a);
      c->listener->on_event(ev(EventKind::requested_deadline_missed, c->topic, s.total_count, s.total_count_change));
    });
    dds_lset_liveliness_changed(lh.l, [](dds_entity_t, dds_liveliness_changed_status_t s, void* a) {
      auto* c = static_cast<EndpointContext*>(a);
      c->listener->on_event(ev(EventKind::liveliness_changed, c->topic, s.alive_count, s.alive_count_change));
    });
    dds_lset_sample_lost(lh.l, [](dds_entity_t, dds_sample_lost_status_t s, void* a) {
      auto* c = static_cast<EndpointContext*>(a);
      c->listener->on_event(ev(EventKind::sample_lost, c->topic, s.total_count, s.total_count_change));
    });
    dds_lset_sample_rejected(lh.l, [](dds_entity_t, dds_sample_rejected_status_t s, void* a) {
      auto* c = static_cast<EndpointContext*>(a);
      c->listener->on_event(ev(EventKind::sample_rejected, c->topic, s.total_count, s.total_count_change));
    });
    reader_ = dds_create_reader(subscriber_, topic, rq.q, lh.l);
    if (reader_ < 0) {
      dds_delete(subscriber_);
      throw Error(fmt::format("{}: Cyclone could not create a reader (QoS {}): {}", spec.topic,
                              describe(spec.qos), dds_strretcode(reader_)));
    }
  }
  ~CycloneReader() override { dds_delete(subscriber_); }

  bool take(std::vector<std::uint8_t>& cdr, SampleInfo& info) override {
    for (;;) {
      ddsi_serdata* sd = nullptr;
      dds_sample_info_t si;
      dds_return_t n = dds_takecdr(reader_, &sd, 1, &si, DDS_ANY_STATE);
      if (n <= 0) return false;
      bool valid = si.valid_data;
      if (valid) {
        cdr.resize(ddsi_serdata_size(sd));
        ddsi_serdata_to_ser(sd, 0, cdr.size(), cdr.data());
        info.source_timestamp_ns = si.source_timestamp;
        info.publisher = publisher(si.publication_handle);
      }
      ddsi_serdata_unref(sd);
      if (valid) return true;
    }
  }
  int matched() const override {
    dds_subscription_matched_status_t s{};
    dds_get_subscription_matched_status(reader_, &s);
    return static_cast<int>(s.current_count);
  }

 private:
  // The participant of a matched writer (its GUID's first 12 bytes), looked up once per writer.
  GuidPrefix publisher(dds_instance_handle_t writer) {
    std::lock_guard lock(publishers_m_);
    auto it = publishers_.find(writer);
    if (it != publishers_.end()) return it->second;
    GuidPrefix g{};
    if (dds_builtintopic_endpoint_t* e = dds_get_matched_publication_data(reader_, writer)) {
      std::copy(e->participant_key.v, e->participant_key.v + g.size(), g.begin());
      dds_builtintopic_free_endpoint(e);
      publishers_.emplace(writer, g);  // (not cached when not found: a writer not matched yet)
    }
    return g;
  }

  EndpointContext ctx_;
  std::mutex publishers_m_;
  std::map<dds_instance_handle_t, GuidPrefix> publishers_;
  dds_entity_t subscriber_ = 0;
  dds_entity_t reader_ = 0;
};

// The shm profile on Cyclone DDS: loopback UDP. Cyclone 0.10's shared memory (iceoryx, with
// the RouDi daemon) carries a custom sertype's samples only as loaned iceoryx chunks with
// serdata ops of its own (plain dds_writecdr() on such a writer delivers nothing to readers
// reached through iceoryx), 0.10.2 never frees the chunks of an unknown writer (fixed in
// 0.10.5), and that path matches readers by topic and type alone, not partitions, which the
// teams' isolation relies on. Said once per process.
constexpr const char* kNoSharedMemory =
    " (shared memory: not on Cyclone DDS 0.10 for this layer's generic type; loopback UDP)";

class CycloneParticipant final : public Participant {
 public:
  CycloneParticipant(const ParticipantOptions& o, const std::string& user_data, PeerListener& peers)
      : options_(o), config_(domain_config(o)), peers_(peers) {
    DomainRegistry::get().acquire(o.domain_id, config_, o.network.name);
    if (o.network.shared_memory) {
      static std::once_flag said;
      std::call_once(said, [] {
        spdlog::info("network profile shm: Cyclone DDS 0.10 stays on loopback UDP: its shared memory (iceoryx) "
                     "carries this layer's generic type only as loaned chunks, and not by partition");
      });
    }
    QosHolder q;
    dds_qset_entity_name(q.q, o.name.c_str());
    dds_qset_userdata(q.q, user_data.data(), user_data.size());
    if (o.security.enabled()) cyclone_config::set_security(q.q, o.security);
    participant_ = dds_create_participant(static_cast<dds_domainid_t>(o.domain_id), q.q, nullptr);
    if (participant_ < 0) {
      DomainRegistry::get().release(o.domain_id);
      throw Error(fmt::format("Cyclone DDS could not create a participant on domain {} with network "
                              "profile '{}'{}: {}",
                              o.domain_id, o.network.name,
                              o.security.enabled() ? fmt::format(" and security {} (certificate, key, signatures "
                                                                 "and permissions are checked here; see the log)",
                                                                 o.security.folder)
                                                   : "",
                              dds_strretcode(participant_)));
    }
    watch_peers();
  }
  ~CycloneParticipant() override {
    dds_delete(participant_);
    DomainRegistry::get().release(options_.domain_id);
  }

  std::unique_ptr<Writer> create_writer(const EndpointSpec& spec, Listener& l) override {
    auto [topic, st] = topic_of(spec);
    return std::make_unique<CycloneWriter>(participant_, topic, st, spec, l);
  }
  std::unique_ptr<Reader> create_reader(const EndpointSpec& spec, Listener& l) override {
    return std::make_unique<CycloneReader>(participant_, topic_of(spec).first, spec, l);
  }
  std::string describe() const override {
    const auto& n = options_.network;
    std::string iface = n.kind == NetworkProfile::Kind::loopback ? "lo" : n.interface_name;
    return fmt::format("Cyclone DDS, domain {}, profile {}{}, interface {} ({}), security {}, config {}",
                       options_.domain_id, n.name, n.shared_memory ? kNoSharedMemory : "", iface, interface_ipv4(iface),
                       options_.security.enabled() ? options_.security.folder : "off", config_);
  }

 private:
  // Discovery's news of other participants: the built-in DCPSParticipant topic, read as it
  // changes (a participant's sample comes before its endpoints match ours).
  void watch_peers() {
    dds_guid_t own{};
    dds_get_guid(participant_, &own);
    std::copy(own.v, own.v + own_.size(), own_.begin());
    ListenerHolder lh(this);
    dds_lset_data_available(lh.l, [](dds_entity_t r, void* a) { static_cast<CycloneParticipant*>(a)->take_peers(r); });
    peer_reader_ = dds_create_reader(participant_, DDS_BUILTIN_TOPIC_DCPSPARTICIPANT, nullptr, lh.l);
    if (peer_reader_ < 0)
      throw Error(fmt::format("Cyclone could not read the built-in participant topic: {}", dds_strretcode(peer_reader_)));
    take_peers(peer_reader_);  // those discovered before the listener was set
  }
  void take_peers(dds_entity_t reader) {
    for (;;) {
      void* sample = nullptr;
      dds_sample_info_t si;
      if (dds_take(reader, &sample, &si, 1, 1) <= 0) return;
      auto* p = static_cast<dds_builtintopic_participant_t*>(sample);
      PeerEvent e;
      std::copy(p->key.v, p->key.v + e.prefix.size(), e.prefix.begin());
      e.gone = si.instance_state != DDS_IST_ALIVE;
      void* value = nullptr;
      size_t size = 0;
      if (si.valid_data && dds_qget_userdata(p->qos, &value, &size) && value) {
        e.user_data.assign(static_cast<const char*>(value), size);
        dds_free(value);
      }
      dds_return_loan(reader, &sample, 1);
      if (e.prefix != own_ && (si.valid_data || e.gone)) peers_.on_peer(e);
    }
  }

  std::pair<dds_entity_t, ddsi_sertype*> topic_of(const EndpointSpec& spec) {
    std::lock_guard lock(m_);
    auto it = topics_.find(spec.topic);
    if (it != topics_.end()) return it->second;
    auto* st = new Sertype;
    st->support = spec.type;
    ddsi_sertype_init(&st->c, std::string(spec.type->name).c_str(), &kSertypeOps, &kSerdataOps, !spec.type->keyed);
    ddsi_sertype* used = &st->c;
    dds_entity_t t = dds_create_topic_sertype(participant_, spec.topic.c_str(), &used, nullptr, nullptr, nullptr);
    if (t < 0) {
      st_free(&st->c);
      throw Error(fmt::format("{}: Cyclone could not create the topic: {}", spec.topic, dds_strretcode(t)));
    }
    topics_.emplace(spec.topic, std::make_pair(t, used));
    return {t, used};
  }

  ParticipantOptions options_;
  std::string config_;
  PeerListener& peers_;
  GuidPrefix own_{};
  dds_entity_t participant_ = 0;
  dds_entity_t peer_reader_ = 0;
  std::mutex m_;
  std::map<std::string, std::pair<dds_entity_t, ddsi_sertype*>> topics_;
};

}  // namespace

std::unique_ptr<Participant> create_cyclonedds(const ParticipantOptions& o, const std::string& user_data,
                                               PeerListener& peers) {
  return std::make_unique<CycloneParticipant>(o, user_data, peers);
}

}  // namespace swarm::dds::backend
