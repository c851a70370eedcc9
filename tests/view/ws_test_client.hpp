// A Foxglove WebSocket client for tests (Boost.Beast, synchronous with deadlines): connect,
// send JSON, take the next frame or the next JSON op within a time limit.
#pragma once

// <utility> before Asio: Boost 1.74's awaitable.hpp uses std::exchange without including it.
// clang-format off
#include <array>
#include <chrono>
#include <cstdint>
#include <cstring>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/websocket.hpp>
#include <nlohmann/json.hpp>
// clang-format on

namespace swarm::view::testing {

struct Frame {
  bool text = false;
  std::string data;
  // Message Data (binary opcode 1): subscription id, timestamp, payload.
  bool is_message() const { return !text && data.size() >= 13 && data[0] == 1; }
  std::uint32_t subscription() const { return static_cast<std::uint32_t>(le(1, 4)); }
  std::uint64_t time_ns() const { return le(5, 8); }
  std::string payload() const { return data.substr(13); }
  nlohmann::json json() const { return nlohmann::json::parse(text ? data : payload(), nullptr, false); }

 private:
  std::uint64_t le(std::size_t at, int n) const {
    std::uint64_t v = 0;
    for (int i = n - 1; i >= 0; --i) v = v << 8 | static_cast<std::uint8_t>(data[at + static_cast<std::size_t>(i)]);
    return v;
  }
};

class Client {
 public:
  explicit Client(std::uint16_t port, const std::string& subprotocol = "foxglove.websocket.v1") : ws_(io_) {
    namespace websocket = boost::beast::websocket;
    boost::asio::ip::tcp::resolver resolver(io_);
    boost::asio::connect(ws_.next_layer(), resolver.resolve("127.0.0.1", std::to_string(port)));
    ws_.set_option(websocket::stream_base::decorator([subprotocol](websocket::request_type& req) {
      req.set(boost::beast::http::field::sec_websocket_protocol, subprotocol);
    }));
    ws_.handshake("127.0.0.1", "/");
  }

  void send(const nlohmann::json& j) {
    ws_.text(true);
    ws_.write(boost::asio::buffer(j.dump()));
  }

  // The next frame, or nothing when none comes within `timeout`.
  std::optional<Frame> next(std::chrono::milliseconds timeout = std::chrono::milliseconds(5000)) {
    if (!reading_) {
      reading_ = true;
      done_ = false;
      ws_.async_read(buffer_, [this](boost::beast::error_code ec, std::size_t) {
        done_ = true;
        error_ = ec;
      });
    }
    io_.restart();
    io_.run_for(timeout);
    if (!done_) return std::nullopt;
    reading_ = false;
    if (error_) return std::nullopt;
    Frame f{ws_.got_text(), boost::beast::buffers_to_string(buffer_.data())};
    buffer_.consume(buffer_.size());
    return f;
  }

  // Frames until a JSON one with this op (the others are kept in `skipped`).
  std::optional<nlohmann::json> next_op(const std::string& op,
                                        std::chrono::milliseconds timeout = std::chrono::milliseconds(5000)) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < deadline) {
      auto f = next(std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now()));
      if (!f) return std::nullopt;
      if (f->text) {
        auto j = f->json();
        if (j.is_object() && j.value("op", "") == op) return j;
      }
      skipped.push_back(*f);
    }
    return std::nullopt;
  }

  // The next Message Data frame (Time and JSON frames are kept in `skipped`).
  std::optional<Frame> next_message(std::chrono::milliseconds timeout = std::chrono::milliseconds(5000)) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < deadline) {
      auto f = next(std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now()));
      if (!f) return std::nullopt;
      if (f->is_message()) return f;
      skipped.push_back(*f);
    }
    return std::nullopt;
  }

  std::vector<Frame> skipped;

 private:
  boost::asio::io_context io_;
  boost::beast::websocket::stream<boost::asio::ip::tcp::socket> ws_;
  boost::beast::flat_buffer buffer_;
  bool reading_ = false, done_ = false;
  boost::beast::error_code error_;
};

}  // namespace swarm::view::testing
