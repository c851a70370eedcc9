// The seam between the vendor-neutral layer and a vendor. A backend moves encoded
// samples (XCDR1 bytes with their 4-byte header) and reports status events; everything
// else (typing, decoding, waiting, logging, counting) is written once, above this seam.
#pragma once

#include <chrono>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "swarm/dds/event.hpp"
#include "swarm/dds/participant.hpp"

namespace swarm::dds::backend {

struct EndpointSpec {
  std::string topic;       // the application's name, e.g. "swarm/mocap/pose"
  const msg::TypeSupport* type = nullptr;
  Qos qos;
  std::string partition;
};

// A remote participant appearing (with its USER_DATA) or going, as discovery reports it.
struct PeerEvent {
  GuidPrefix prefix{};
  std::string user_data;
  bool gone = false;
};

// Implemented above the seam, by the layer's participant: discovery's news. Called from
// vendor threads, before the peer's endpoints match ours.
class PeerListener {
 public:
  virtual void on_peer(const PeerEvent& e) = 0;

 protected:
  ~PeerListener() = default;
};

// Implemented above the seam. Called from vendor threads; must not call back into the
// endpoint's destructor.
class Listener {
 public:
  virtual void on_data_available() = 0;
  virtual void on_event(const Event& e) = 0;

 protected:
  ~Listener() = default;
};

class Writer {
 public:
  virtual ~Writer() = default;
  // Returns "" or the vendor's reason for not sending.
  virtual std::string write(std::span<const std::uint8_t> cdr) = 0;
  // A sample of a burst: the vendor may hold it to pack it with the next ones into fewer
  // datagrams (Cyclone DDS: its write batch) until flush(). A vendor that cannot just writes it.
  virtual std::string write_held(std::span<const std::uint8_t> cdr) { return write(cdr); }
  virtual void flush() {}
  virtual int matched() const = 0;
  // Reliable writers: true once every matched reader acknowledged everything written.
  virtual bool wait_acknowledged(std::chrono::milliseconds timeout) = 0;
};

class Reader {
 public:
  virtual ~Reader() = default;
  // Takes the next valid sample (skipping disposals and other invalid samples), with its
  // source time and its publisher's GUID prefix.
  virtual bool take(std::vector<std::uint8_t>& cdr, SampleInfo& info) = 0;
  virtual int matched() const = 0;
};

class Participant {
 public:
  virtual ~Participant() = default;
  // Throws swarm::Error with the vendor's reason when the endpoint cannot be created.
  virtual std::unique_ptr<Writer> create_writer(const EndpointSpec& spec, Listener& l) = 0;
  virtual std::unique_ptr<Reader> create_reader(const EndpointSpec& spec, Listener& l) = 0;
  virtual std::string describe() const = 0;
};

// Each throws swarm::Error when the participant cannot be created with the profile. The
// vendors' participants announce `user_data` (USER_DATA QoS) and report the others' to
// `peers` (the in-process transport has one build: neither).
std::unique_ptr<Participant> create_inproc(const ParticipantOptions& o);
#ifdef SWARM_HAVE_FASTDDS
std::unique_ptr<Participant> create_fastdds(const ParticipantOptions& o, const std::string& user_data,
                                            PeerListener& peers);
#endif
#ifdef SWARM_HAVE_CYCLONEDDS
std::unique_ptr<Participant> create_cyclonedds(const ParticipantOptions& o, const std::string& user_data,
                                               PeerListener& peers);
#endif

// The DDS specification's QoS policy ids (both vendors use them) as names, for messages.
std::string policy_name(int dds_policy_id);

// Both vendors compare QoS the same way; the in-process transport uses this directly.
// Returns the name of the first incompatible policy ("" if compatible).
std::string incompatible_policy(const Qos& offered, const Qos& requested);

}  // namespace swarm::dds::backend
