#include "swarm/view/ws_server.hpp"

// <utility> before Asio: Boost 1.74's awaitable.hpp uses std::exchange without including it.
// clang-format off
#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cstring>
#include <deque>
#include <map>
#include <mutex>
#include <thread>
#include <utility>

#include <arpa/inet.h>
#include <ifaddrs.h>
#include <netinet/in.h>

#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>
// clang-format on

#include "swarm/core/clock.hpp"
#include "swarm/core/error.hpp"

namespace swarm::view {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
using tcp = asio::ip::tcp;
using Json = nlohmann::json;
using Clock = std::chrono::steady_clock;

namespace {

constexpr std::string_view kSubprotocol = "foxglove.websocket.v1";

struct Payload {
  std::uint64_t time_ns = 0;
  std::uint64_t source_ns = 0;
  std::shared_ptr<const std::vector<std::uint8_t>> bytes;
};

struct Channel {
  ChannelSpec spec;
  std::uint32_t id = 0;
  Clock::time_point last_sent{};  // the epoch until the first message goes
  ChannelStats stats;
};

// A text frame or a binary one (Time) that goes before any message data.
struct Control {
  bool text = true;
  std::string data;
};

void put_le(std::uint8_t* p, std::uint64_t v, int bytes) {
  for (int i = 0; i < bytes; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}

Json channel_json(const Channel& c) {
  Json j{{"id", c.id},
         {"topic", c.spec.topic},
         {"encoding", c.spec.encoding},
         {"schemaName", c.spec.schema_name},
         {"schema", c.spec.schema}};
  if (!c.spec.schema_encoding.empty()) j["schemaEncoding"] = c.spec.schema_encoding;
  return j;
}

std::string status_json(int level, const std::string& message) {
  return Json{{"op", "status"}, {"level", level}, {"message", message}}.dump();
}

}  // namespace

struct WsServer::Impl {
  ServerOptions options;
  asio::io_context io;
  tcp::acceptor acceptor{io};
  std::thread thread;
  std::atomic<bool> finished{false};
  std::string session_id;

  mutable std::mutex m;  // everything below, and every session's queues
  std::map<std::uint32_t, Channel> channels;
  std::uint32_t next_channel = 1;
  std::vector<std::shared_ptr<WsSession>> sessions;
  std::uint64_t connections = 0, http_requests = 0, stalled = 0;
  std::vector<float> latency_ms;  // a ring of the last kLatencySamples
  std::uint64_t latency_count = 0;
  bool stopped = false;
  static constexpr std::size_t kLatencySamples = 100'000;

  void add_latency(std::uint64_t source_ns) {  // under m
    const auto now = system_now_ns();
    const float ms = now > source_ns ? static_cast<float>(static_cast<double>(now - source_ns) * 1e-6f) : 0.0f;
    if (latency_ms.size() < kLatencySamples)
      latency_ms.push_back(ms);
    else
      latency_ms[latency_count % kLatencySamples] = ms;
    ++latency_count;
  }

  void accept();
  void remove(const WsSession* s);
};

// One WebSocket client. Its queues live under the server's mutex; the I/O runs on the
// server's single thread.
class WsSession : public std::enable_shared_from_this<WsSession> {
 public:
  WsSession(beast::tcp_stream stream, WsServer::Impl* server)
      : ws_(std::move(stream)), server_(server), watch_(ws_.get_executor()) {}

  void start(http::request<http::string_body> req) {
    ws_.set_option(websocket::stream_base::timeout::suggested(beast::role_type::server));
    ws_.set_option(websocket::stream_base::decorator([](websocket::response_type& res) {
      res.set(http::field::sec_websocket_protocol, std::string(kSubprotocol));
      res.set(http::field::server, "swarm view");
    }));
    ws_.async_accept(req, [self = shared_from_this()](beast::error_code ec) {
      if (ec) return self->closed(ec);
      self->opened();
    });
  }

  // Under the server's mutex.
  void queue_control(Control c) {
    control_.push_back(std::move(c));
    kick();
  }
  // Under the server's mutex: a message for each subscription to `channel`.
  void queue_message(Channel& channel, const Payload& p) {
    auto it = by_channel_.find(channel.id);
    if (it == by_channel_.end()) return;
    auto& q = subs_[it->second].queue;
    const bool large = p.bytes->size() >= server_->options.large_bytes;
    const std::size_t bound =
        std::max<std::size_t>(1, large ? server_->options.queue_large : server_->options.queue_messages);
    while (q.size() >= bound) {
      q.pop_front();
      ++channel.stats.dropped;
    }
    q.push_back(p);
    kick();
  }
  bool subscribed_to(std::uint32_t channel) const { return by_channel_.count(channel) > 0; }
  void unsubscribe_channel(std::uint32_t channel) {
    auto it = by_channel_.find(channel);
    if (it == by_channel_.end()) return;
    subs_.erase(it->second);
    by_channel_.erase(it);
  }
  void shutdown() {
    beast::error_code ec;
    beast::get_lowest_layer(ws_).socket().shutdown(tcp::socket::shutdown_both, ec);
    beast::get_lowest_layer(ws_).socket().close(ec);
  }

 private:
  struct Sub {
    std::uint32_t channel = 0;
    std::deque<Payload> queue;
  };

  void opened() {
    {
      std::lock_guard lock(server_->m);
      if (server_->stopped) return;
      ++server_->connections;
      server_->sessions.push_back(shared_from_this());
      Json info{{"op", "serverInfo"},
                {"name", server_->options.name},
                {"capabilities", Json::array({"time"})},
                {"supportedEncodings", Json::array()},
                {"metadata", Json::object()},
                {"sessionId", server_->session_id}};
      control_.push_back({true, info.dump()});
      Json channels = Json::array();
      for (const auto& [id, c] : server_->channels) channels.push_back(channel_json(c));
      control_.push_back({true, Json{{"op", "advertise"}, {"channels", channels}}.dump()});
      kick();
    }
    peer_ = peer();
    spdlog::info("view: a client connected from {}", peer_);
    read();
    watch();
  }

  // Every half second: a write pending for longer than the stall timeout ends the session.
  void watch() {
    watch_.expires_after(std::chrono::milliseconds(500));
    watch_.async_wait([self = shared_from_this()](beast::error_code ec) {
      if (ec) return;
      bool stalled = false;
      {
        std::lock_guard lock(self->server_->m);
        if (self->gone_) return;
        stalled = self->writing_ && Clock::now() - self->write_started_ >
                                        std::chrono::duration<double>(self->server_->options.stall_timeout_s);
        if (stalled) ++self->server_->stalled;
      }
      if (!stalled) return self->watch();
      spdlog::warn("view: the client at {} took nothing for {} s: disconnected (its queues dropped)", self->peer_,
                   self->server_->options.stall_timeout_s);
      self->shutdown();
    });
  }

  std::string peer() {
    beast::error_code ec;
    auto ep = beast::get_lowest_layer(ws_).socket().remote_endpoint(ec);
    return ec ? std::string("?") : fmt::format("{}:{}", ep.address().to_string(), ep.port());
  }

  void read() {
    ws_.async_read(in_, [self = shared_from_this()](beast::error_code ec, std::size_t) {
      if (ec) return self->closed(ec);
      if (self->ws_.got_text()) self->handle(beast::buffers_to_string(self->in_.data()));
      self->in_.consume(self->in_.size());
      self->read();
    });
  }

  // A client's JSON request; what cannot be done is answered with an error Status.
  void handle(const std::string& text) {
    std::lock_guard lock(server_->m);
    auto error = [&](const std::string& why) { control_.push_back({true, status_json(2, why)}); };
    Json j = Json::parse(text, nullptr, false);
    if (j.is_discarded() || !j.is_object() || !j.contains("op") || !j["op"].is_string()) {
      error("not a JSON object with a string \"op\"");
      kick();
      return;
    }
    const std::string op = j["op"];
    if (op == "subscribe" && j.contains("subscriptions") && j["subscriptions"].is_array()) {
      for (const auto& s : j["subscriptions"]) {
        if (!s.is_object() || !s.contains("id") || !s.contains("channelId") || !s["id"].is_number_unsigned() ||
            !s["channelId"].is_number_unsigned()) {
          error("subscribe: each subscription needs unsigned \"id\" and \"channelId\"");
          continue;
        }
        const auto id = s["id"].get<std::uint32_t>(), channel = s["channelId"].get<std::uint32_t>();
        auto c = server_->channels.find(channel);
        if (c == server_->channels.end())
          error(fmt::format("subscribe: no channel {}", channel));
        else if (subs_.count(id))
          error(fmt::format("subscribe: subscription id {} is in use", id));
        else if (by_channel_.count(channel))
          error(fmt::format("subscribe: already subscribed to channel {} ({})", channel, c->second.spec.topic));
        else {
          subs_[id].channel = channel;
          by_channel_[channel] = id;
          ++c->second.stats.subscribers;
        }
      }
    } else if (op == "unsubscribe" && j.contains("subscriptionIds") && j["subscriptionIds"].is_array()) {
      for (const auto& s : j["subscriptionIds"]) {
        auto it = s.is_number_unsigned() ? subs_.find(s.get<std::uint32_t>()) : subs_.end();
        if (it == subs_.end()) {
          error(fmt::format("unsubscribe: no subscription {}", s.dump()));
          continue;
        }
        if (auto c = server_->channels.find(it->second.channel); c != server_->channels.end())
          --c->second.stats.subscribers;
        by_channel_.erase(it->second.channel);
        subs_.erase(it);
      }
    } else {
      error(fmt::format("unsupported or malformed op \"{}\" (this server supports subscribe and unsubscribe)", op));
    }
    kick();
  }

  // Under the server's mutex: start a write on the I/O thread unless one is running.
  void kick() {
    if (writing_ || gone_ || kicked_) return;
    kicked_ = true;
    asio::post(ws_.get_executor(), [self = shared_from_this()] { self->pump(); });
  }

  // The next frame: control first, then a small message (round robin over the
  // subscriptions), then a large one.
  void pump() {
    std::unique_lock lock(server_->m);
    kicked_ = false;
    if (writing_ || gone_) return;
    if (!control_.empty()) {
      current_control_ = std::move(control_.front());
      control_.pop_front();
      writing_ = true;
      write_started_ = Clock::now();
      lock.unlock();
      ws_.text(current_control_.text);
      ws_.async_write(asio::buffer(current_control_.data),
                      [self = shared_from_this()](beast::error_code ec, std::size_t) { self->written(ec); });
      return;
    }
    Sub* pick = nullptr;
    std::uint32_t pick_id = 0;
    for (int pass = 0; pass < 2 && !pick; ++pass) {
      auto it = subs_.upper_bound(last_sub_);
      for (std::size_t n = 0; n < subs_.size() && !pick; ++n, ++it) {
        if (it == subs_.end()) it = subs_.begin();
        auto& q = it->second.queue;
        if (!q.empty() && (pass == 1 || q.front().bytes->size() < server_->options.large_bytes))
          pick = &it->second, pick_id = it->first;
      }
    }
    if (!pick) return;
    last_sub_ = pick_id;
    current_ = std::move(pick->queue.front());
    pick->queue.pop_front();
    if (auto c = server_->channels.find(pick->channel); c != server_->channels.end()) ++c->second.stats.sent;
    header_[0] = 0x01;
    put_le(&header_[1], pick_id, 4);
    put_le(&header_[5], current_.time_ns, 8);
    server_->add_latency(current_.source_ns ? current_.source_ns : current_.time_ns);
    writing_ = true;
    write_started_ = Clock::now();
    lock.unlock();
    ws_.binary(true);
    std::array<asio::const_buffer, 2> frame{asio::buffer(header_), asio::buffer(*current_.bytes)};
    ws_.async_write(frame, [self = shared_from_this()](beast::error_code ec, std::size_t) { self->written(ec); });
  }

  void written(beast::error_code ec) {
    {
      std::lock_guard lock(server_->m);
      writing_ = false;
      current_.bytes.reset();
    }
    if (ec) return closed(ec);
    pump();
  }

  void closed(beast::error_code ec) {
    {
      std::lock_guard lock(server_->m);
      if (gone_) return;
      gone_ = true;
      for (const auto& [channel, sub] : by_channel_)
        if (auto c = server_->channels.find(channel); c != server_->channels.end()) --c->second.stats.subscribers;
      subs_.clear();
      by_channel_.clear();
      control_.clear();
    }
    watch_.cancel();
    if (ec != websocket::error::closed && ec != asio::error::operation_aborted && ec != asio::error::eof)
      spdlog::debug("view: a client left: {}", ec.message());
    spdlog::info("view: a client disconnected");
    server_->remove(this);
  }

  websocket::stream<beast::tcp_stream> ws_;
  WsServer::Impl* server_;
  beast::flat_buffer in_;
  // Under the server's mutex.
  std::map<std::uint32_t, Sub> subs_;                  // by subscription id
  std::map<std::uint32_t, std::uint32_t> by_channel_;  // channel -> subscription id
  std::deque<Control> control_;
  std::uint32_t last_sub_ = 0;
  bool writing_ = false, gone_ = false, kicked_ = false;
  Clock::time_point write_started_{};
  asio::steady_timer watch_;
  std::string peer_;
  // The frame being written (I/O thread).
  Control current_control_;
  Payload current_;
  std::array<std::uint8_t, 13> header_{};
};

// A connection's first request: a WebSocket upgrade, or plain HTTP (the page).
class HttpSession : public std::enable_shared_from_this<HttpSession> {
 public:
  HttpSession(tcp::socket socket, WsServer::Impl* server) : stream_(std::move(socket)), server_(server) {}
  void start() {
    stream_.expires_after(std::chrono::seconds(10));
    http::async_read(stream_, buffer_, req_, [self = shared_from_this()](beast::error_code ec, std::size_t) {
      if (!ec) self->route();
    });
  }

 private:
  void route() {
    if (websocket::is_upgrade(req_)) {
      const auto offered = std::string(req_[http::field::sec_websocket_protocol]);
      if (offered.find(kSubprotocol) == std::string::npos) {
        return answer(http::status::bad_request, "text/plain",
                      fmt::format("this server speaks the WebSocket subprotocol {} only\n", kSubprotocol));
      }
      stream_.expires_never();
      std::make_shared<WsSession>(std::move(stream_), server_)->start(std::move(req_));
      return;
    }
    {
      std::lock_guard lock(server_->m);
      ++server_->http_requests;
    }
    const auto target = std::string(req_.target());
    if (req_.method() == http::verb::get && (target == "/" || target == "/index.html") &&
        !server_->options.page.empty())
      return answer(http::status::ok, "text/html; charset=utf-8", server_->options.page);
    answer(http::status::not_found, "text/plain",
           "not found (the view is at /; WebSocket clients use the "
           "foxglove.websocket.v1 subprotocol on this port)\n");
  }

  void answer(http::status status, const char* type, std::string body) {
    res_ = {status, req_.version()};
    res_.set(http::field::server, "swarm view");
    res_.set(http::field::content_type, type);
    res_.set(http::field::cache_control, "no-store");
    res_.keep_alive(false);
    res_.body() = std::move(body);
    res_.prepare_payload();
    http::async_write(stream_, res_, [self = shared_from_this()](beast::error_code, std::size_t) {
      beast::error_code ec;
      self->stream_.socket().shutdown(tcp::socket::shutdown_send, ec);
    });
  }

  beast::tcp_stream stream_;
  WsServer::Impl* server_;
  beast::flat_buffer buffer_;
  http::request<http::string_body> req_;
  http::response<http::string_body> res_;
};

std::string bind_address(const std::string& text, const std::string& flag) {
  beast::error_code ec;
  asio::ip::make_address(text, ec);
  if (!ec) return text;
  ifaddrs* list = nullptr;
  if (getifaddrs(&list) != 0) throw Error(fmt::format("{} {}: cannot list the network interfaces", flag, text));
  std::string found;
  for (auto* a = list; a && found.empty(); a = a->ifa_next)
    if (a->ifa_addr && a->ifa_addr->sa_family == AF_INET && text == a->ifa_name) {
      char buf[INET_ADDRSTRLEN] = {};
      sockaddr_in in{};
      std::memcpy(&in, a->ifa_addr, sizeof in);
      if (inet_ntop(AF_INET, &in.sin_addr, buf, sizeof buf)) found = buf;
    }
  freeifaddrs(list);
  if (found.empty())
    throw Error(fmt::format("{} {}: not an IP address, nor a network interface with an IPv4 address", flag, text));
  return found;
}

void WsServer::Impl::accept() {
  acceptor.async_accept(asio::make_strand(io), [this](beast::error_code ec, tcp::socket socket) {
    if (ec) return;  // closed by stop()
    beast::error_code ignored;
    socket.set_option(tcp::no_delay(true), ignored);  // small frames go at once (no Nagle)
    std::make_shared<HttpSession>(std::move(socket), this)->start();
    accept();
  });
}

void WsServer::Impl::remove(const WsSession* s) {
  std::lock_guard lock(m);
  std::erase_if(sessions, [s](const auto& p) { return p.get() == s; });
}

WsServer::WsServer(ServerOptions options) : impl_(std::make_shared<Impl>()) {
  auto& d = *impl_;
  d.options = std::move(options);
  d.session_id = std::to_string(std::chrono::system_clock::now().time_since_epoch().count());
  try {
    tcp::endpoint ep{asio::ip::make_address(d.options.address), d.options.port};
    d.acceptor.open(ep.protocol());
    d.acceptor.set_option(asio::socket_base::reuse_address(true));
    d.acceptor.bind(ep);
    d.acceptor.listen(asio::socket_base::max_listen_connections);
  } catch (const std::exception& e) {
    throw Error(fmt::format("view: cannot listen on {} port {}: {}", d.options.address, d.options.port, e.what()));
  }
  d.accept();
  d.thread = std::thread([&d] {
    for (;;) {
      try {
        d.io.run();
        break;
      } catch (const std::exception& e) {
        spdlog::error("view: {}", e.what());
      }
    }
    d.finished = true;
  });
}

WsServer::~WsServer() { stop(); }

void WsServer::stop() {
  auto& d = *impl_;
  {
    std::lock_guard lock(d.m);
    if (d.stopped) return;
    d.stopped = true;
  }
  asio::post(d.io, [&d] {
    beast::error_code ec;
    d.acceptor.close(ec);
    std::vector<std::shared_ptr<WsSession>> sessions;
    {
      std::lock_guard lock(d.m);
      sessions = d.sessions;
    }
    for (auto& s : sessions) s->shutdown();
  });
  const auto deadline = Clock::now() + std::chrono::seconds(2);
  while (!d.finished && Clock::now() < deadline) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  d.io.stop();  // whatever is still pending (a half-open HTTP request) is abandoned
  if (d.thread.joinable()) d.thread.join();
  std::lock_guard lock(d.m);
  d.sessions.clear();
}

std::uint32_t WsServer::add_channel(ChannelSpec spec) {
  auto& d = *impl_;
  std::lock_guard lock(d.m);
  const auto id = d.next_channel++;
  auto& c = d.channels[id];
  c.spec = std::move(spec);
  c.id = id;
  c.stats.id = id;
  c.stats.topic = c.spec.topic;
  const auto text = Json{{"op", "advertise"}, {"channels", Json::array({channel_json(c)})}}.dump();
  for (auto& s : d.sessions) s->queue_control({true, text});
  return id;
}

void WsServer::publish(std::uint32_t channel, std::uint64_t time_ns, std::span<const std::uint8_t> payload,
                       std::uint64_t source_ns) {
  auto& d = *impl_;
  {
    std::lock_guard lock(d.m);
    auto it = d.channels.find(channel);
    if (it == d.channels.end() || d.stopped) return;
    auto& c = it->second;
    ++c.stats.published;
    const auto now = Clock::now();
    if (c.spec.max_rate_hz > 0 && c.last_sent != Clock::time_point{} &&
        now - c.last_sent < std::chrono::duration<double>(1.0 / c.spec.max_rate_hz)) {
      ++c.stats.throttled;
      return;
    }
    c.last_sent = now;
    bool anyone = false;
    for (auto& s : d.sessions) anyone = anyone || s->subscribed_to(channel);
    if (!anyone) return;
  }
  // The one copy, made outside the lock (the I/O thread needs it to send).
  Payload p{time_ns, source_ns, std::make_shared<const std::vector<std::uint8_t>>(payload.begin(), payload.end())};
  std::lock_guard lock(d.m);
  auto& c = d.channels.at(channel);  // channels are never removed
  for (auto& s : d.sessions) s->queue_message(c, p);
}

void WsServer::publish(std::uint32_t channel, std::uint64_t time_ns, std::string_view text) {
  publish(channel, time_ns, {reinterpret_cast<const std::uint8_t*>(text.data()), text.size()});
}

void WsServer::broadcast_time(std::uint64_t time_ns) {
  auto& d = *impl_;
  std::string frame(9, '\0');
  frame[0] = 0x02;
  put_le(reinterpret_cast<std::uint8_t*>(frame.data()) + 1, time_ns, 8);
  std::lock_guard lock(d.m);
  for (auto& s : d.sessions) s->queue_control({false, frame});
}

void WsServer::broadcast_status(int level, const std::string& message) {
  auto& d = *impl_;
  const auto text = status_json(level, message);
  std::lock_guard lock(d.m);
  for (auto& s : d.sessions) s->queue_control({true, text});
}

std::uint16_t WsServer::port() const {
  beast::error_code ec;
  auto ep = impl_->acceptor.local_endpoint(ec);
  return ec ? impl_->options.port : ep.port();
}

ServerStats WsServer::stats() const {
  auto& d = *impl_;
  std::lock_guard lock(d.m);
  ServerStats s;
  s.clients = static_cast<int>(d.sessions.size());
  s.connections = d.connections;
  s.http_requests = d.http_requests;
  s.stalled = d.stalled;
  s.latency_samples = d.latency_count;
  if (!d.latency_ms.empty()) {
    auto v = d.latency_ms;
    auto at = [&v](double q) {
      auto k = static_cast<std::size_t>(q * static_cast<double>(v.size() - 1));
      std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
      return static_cast<double>(v[k]);
    };
    s.latency_p50_ms = at(0.5);
    s.latency_p99_ms = at(0.99);
  }
  for (const auto& [id, c] : d.channels) s.channels.push_back(c.stats);
  return s;
}

}  // namespace swarm::view
