// A Foxglove WebSocket server (subprotocol `foxglove.websocket.v1`, foxglove/ws-protocol's
// docs/spec.md): channels advertised to every client, subscribe and unsubscribe per client,
// binary Message Data and Time, Status messages; the same port answers plain HTTP GET with
// one page (the built-in browser view). No DDS here: `swarm view` feeds it.
//
// Flow control, per client and channel: each subscription has a bounded queue; when it is
// full the oldest message goes (a live view wants the newest) and is counted as dropped. The
// sender takes small messages (under `large_bytes`) before large ones, so a camera frame
// never holds up a pose. A channel's `max_rate_hz` throttles it for every client (counted as
// throttled). One I/O thread; `publish`, `add_channel`, `stats` may be called from any thread.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

namespace swarm::view {

class WsSession;
class HttpSession;

struct ChannelSpec {
  std::string topic;
  std::string encoding;  // "cdr", "json"
  std::string schema_name;
  std::string schema;           // the schema text (omgidl, JSON Schema)
  std::string schema_encoding;  // "omgidl", "jsonschema"
  double max_rate_hz = 0;       // 0: every message
};

struct ServerOptions {
  std::string address = "127.0.0.1";  // an IPv4 or IPv6 address to bind
  std::uint16_t port = 8765;          // 0: any free port (port() tells which)
  std::string name = "swarm view";    // Server Info's name
  std::size_t queue_messages = 32;    // per client and channel, small messages
  std::size_t queue_large = 2;        // per client and channel, large messages
  std::size_t large_bytes = 64 * 1024;
  std::string page;  // the HTML answered to GET / ("" : 404)
  // A client whose socket takes nothing for this long while a frame waits is disconnected
  // (a client that never reads); its queues go with it, the others are not held up.
  double stall_timeout_s = 10;
};

struct ChannelStats {
  std::uint32_t id = 0;
  std::string topic;
  std::uint64_t published = 0;  // handed to publish()
  std::uint64_t throttled = 0;  // not sent to anyone: within 1 / max_rate_hz of the last one
  std::uint64_t sent = 0;       // messages written to clients (summed over clients)
  std::uint64_t dropped = 0;    // pushed out of a full client queue (summed over clients)
  int subscribers = 0;
};

struct ServerStats {
  int clients = 0;
  std::uint64_t stalled = 0;  // clients disconnected for taking nothing (stall_timeout_s)
  // Latency from publication (publish()'s source time) to the frame handed to the socket,
  // over the last 100,000 messages sent.
  std::uint64_t latency_samples = 0;
  double latency_p50_ms = 0, latency_p99_ms = 0;
  std::uint64_t connections = 0;  // since start, WebSocket clients
  std::uint64_t http_requests = 0;
  std::vector<ChannelStats> channels;
};

// `text` as an address to bind: an IPv4 or IPv6 address as it is, or a network interface's
// name ("lo", "eth0", a veth) as its first IPv4 address. Throws swarm::Error naming the flag
// when it is neither.
std::string bind_address(const std::string& text, const std::string& flag = "--address");

class WsServer {
 public:
  // Binds and starts the I/O thread; throws swarm::Error naming the address and port when
  // it cannot listen.
  explicit WsServer(ServerOptions options);
  ~WsServer();  // stop()
  WsServer(const WsServer&) = delete;
  WsServer& operator=(const WsServer&) = delete;

  // A new channel, advertised to the clients connected now and to every later one.
  std::uint32_t add_channel(ChannelSpec spec);
  // One message on `channel` (log time in ns since the epoch); copied once, shared by clients.
  // `source_ns`: when it was published (a DDS source timestamp, system clock), for the
  // latency figures; 0: time_ns.
  void publish(std::uint32_t channel, std::uint64_t time_ns, std::span<const std::uint8_t> payload,
               std::uint64_t source_ns = 0);
  void publish(std::uint32_t channel, std::uint64_t time_ns, std::string_view text);
  // Binary Time to every client (the `time` capability).
  void broadcast_time(std::uint64_t time_ns);
  // A Status message to every client (level 0 info, 1 warning, 2 error).
  void broadcast_status(int level, const std::string& message);

  std::uint16_t port() const;
  ServerStats stats() const;
  // Closes every connection and joins the I/O thread. Idempotent.
  void stop();

 private:
  friend class WsSession;
  friend class HttpSession;
  struct Impl;
  std::shared_ptr<Impl> impl_;
};

}  // namespace swarm::view
