// The Foxglove WebSocket server against a client on loopback: the handshake's messages,
// subscribe and unsubscribe, Message Data framing, errors as Status, the rate limit, the
// bounded queues (drops counted exactly, small messages before large ones), the page.
#include "swarm/view/ws_server.hpp"

#include <gtest/gtest.h>

#include <boost/asio.hpp>
#include <boost/beast/http.hpp>
#include <set>
#include <thread>

#include "support/eventually.hpp"
#include "swarm/core/error.hpp"
#include "ws_test_client.hpp"

namespace swarm::view {
namespace {

using testing::Client;
using namespace std::chrono_literals;

ServerOptions local() {
  ServerOptions o;
  o.port = 0;
  o.page = "<!doctype html><canvas></canvas>";
  return o;
}

// Waits (with a deadline) until `pred` holds on the server's counters.
template <class Pred>
bool eventually(const WsServer& s, Pred pred) {
  return test::eventually([&] { return pred(s.stats()); });
}

int subscribers(const ServerStats& s, std::uint32_t channel) {
  for (const auto& c : s.channels)
    if (c.id == channel) return c.subscribers;
  return -1;
}

// True when `c` receives a message with this payload within a few seconds.
bool receives(Client& c, const std::string& payload) {
  while (auto m = c.next_message(2s))
    if (m->payload() == payload) return true;
  return false;
}

const ChannelStats& channel(const ServerStats& s, std::uint32_t id) {
  for (const auto& c : s.channels)
    if (c.id == id) return c;
  throw std::logic_error("no channel");
}

TEST(WsServer, AdvertisesSubscribesAndSendsMessageData) {
  WsServer server(local());
  const auto a =
      server.add_channel({"red/swarm/agent/state", "cdr", "swarm_idl::AgentState", "module x {};", "omgidl"});
  const auto b = server.add_channel({"swarm/view/scene", "json", "foxglove.SceneUpdate", "{}", "jsonschema"});
  Client c(server.port());
  auto info = c.next_op("serverInfo");
  ASSERT_TRUE(info);
  EXPECT_EQ((*info)["capabilities"], nlohmann::json::array({"time"}));
  auto adv = c.next_op("advertise");
  ASSERT_TRUE(adv);
  ASSERT_EQ((*adv)["channels"].size(), 2u);
  EXPECT_EQ((*adv)["channels"][0]["topic"], "red/swarm/agent/state");
  EXPECT_EQ((*adv)["channels"][0]["encoding"], "cdr");
  EXPECT_EQ((*adv)["channels"][0]["schemaName"], "swarm_idl::AgentState");
  EXPECT_EQ((*adv)["channels"][0]["schemaEncoding"], "omgidl");
  EXPECT_EQ((*adv)["channels"][0]["id"], a);

  c.send({{"op", "subscribe"}, {"subscriptions", {{{"id", 7}, {"channelId", a}}}}});
  ASSERT_TRUE(eventually(server, [&](const ServerStats& s) { return subscribers(s, a) == 1; }));
  server.publish(a, 111, "one");
  server.publish(b, 112, "not subscribed");
  server.publish(a, 113, "two");
  auto m1 = c.next_message(), m2 = c.next_message();
  ASSERT_TRUE(m1 && m2);
  EXPECT_EQ(m1->subscription(), 7u);
  EXPECT_EQ(m1->time_ns(), 111u);
  EXPECT_EQ(m1->payload(), "one");
  EXPECT_EQ(m2->payload(), "two");  // b's message never came between them

  // Moved from a to b: a's messages stop, b's come under the new subscription id.
  c.send({{"op", "unsubscribe"}, {"subscriptionIds", {7}}});
  c.send({{"op", "subscribe"}, {"subscriptions", {{{"id", 8}, {"channelId", b}}}}});
  ASSERT_TRUE(
      eventually(server, [&](const ServerStats& s) { return subscribers(s, a) == 0 && subscribers(s, b) == 1; }));
  server.publish(a, 114, "after unsubscribe");
  server.publish(b, 115, "{\"scene\":1}");
  auto m3 = c.next_message();
  ASSERT_TRUE(m3);
  EXPECT_EQ(m3->subscription(), 8u);
  EXPECT_EQ(m3->json()["scene"], 1);

  // A channel added later is advertised to the connected client.
  const auto late = server.add_channel({"late", "json", "x", "{}", "jsonschema"});
  auto adv2 = c.next_op("advertise");
  ASSERT_TRUE(adv2);
  EXPECT_EQ((*adv2)["channels"][0]["id"], late);
  server.broadcast_time(42);
  bool got_time = false;
  for (int i = 0; i < 5 && !got_time; ++i)
    if (auto f = c.next(2s); f && !f->text && f->data.size() == 9 && f->data[0] == 2) got_time = true;
  EXPECT_TRUE(got_time);
}

TEST(WsServer, BadRequestsGetAnErrorStatusAndTheConnectionStays) {
  WsServer server(local());
  const auto a = server.add_channel({"a", "json", "x", "{}", "jsonschema"});
  Client c(server.port());
  ASSERT_TRUE(c.next_op("advertise"));
  auto status = [&] {
    auto s = c.next_op("status");
    return s ? std::make_pair((*s)["level"].get<int>(), (*s)["message"].get<std::string>())
             : std::make_pair(-1, std::string());
  };
  c.send(nlohmann::json("not an object"));
  auto s1 = status();
  EXPECT_EQ(s1.first, 2);
  EXPECT_NE(s1.second.find("op"), std::string::npos) << s1.second;
  c.send({{"op", "subscribe"}, {"subscriptions", {{{"id", 1}, {"channelId", 99}}}}});
  EXPECT_NE(status().second.find("no channel 99"), std::string::npos);
  c.send({{"op", "subscribe"}, {"subscriptions", {{{"id", 1}, {"channelId", a}}, {{"id", 1}, {"channelId", a}}}}});
  EXPECT_NE(status().second.find("subscription id 1 is in use"), std::string::npos);
  c.send({{"op", "unsubscribe"}, {"subscriptionIds", {5}}});
  EXPECT_NE(status().second.find("no subscription 5"), std::string::npos);
  c.send({{"op", "setParameters"}, {"parameters", nlohmann::json::array()}});
  EXPECT_NE(status().second.find("setParameters"), std::string::npos);
  server.publish(a, 1, "still here");
  auto m = c.next_message();
  ASSERT_TRUE(m);
  EXPECT_EQ(m->payload(), "still here");
}

TEST(WsServer, TheRateLimitThrottlesAChannelForEveryone) {
  WsServer server(local());
  ChannelSpec spec{"swarm/camera/image", "cdr", "x", "", "omgidl"};
  spec.max_rate_hz = 5;
  const auto a = server.add_channel(spec);
  Client c(server.port());
  c.send({{"op", "subscribe"}, {"subscriptions", {{{"id", 1}, {"channelId", a}}}}});
  ASSERT_TRUE(eventually(server, [&](const ServerStats& s) { return subscribers(s, a) == 1; }));
  const auto start = std::chrono::steady_clock::now();
  for (int i = 0; i < 50; ++i) server.publish(a, static_cast<std::uint64_t>(i), std::to_string(i));
  const double took_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  auto first = c.next_message();
  ASSERT_TRUE(first);
  EXPECT_EQ(first->payload(), "0");
  const auto st = channel(server.stats(), a);  // a copy: the stats are a temporary
  EXPECT_EQ(st.published, 50u);
  // At most one message per 0.2 s passed during the burst.
  EXPECT_LE(50u - st.throttled, 1u + static_cast<std::uint64_t>(took_s * 5)) << took_s;
}

TEST(WsServer, FullQueuesDropTheOldestAndSmallMessagesOvertakeLargeOnes) {
  auto o = local();
  o.queue_large = 2;
  WsServer server(o);
  const auto big = server.add_channel({"frames", "cdr", "x", "", "omgidl"});
  const auto small = server.add_channel({"poses", "cdr", "x", "", "omgidl"});
  Client c(server.port());
  c.send(
      {{"op", "subscribe"}, {"subscriptions", {{{"id", 1}, {"channelId", big}}, {{"id", 2}, {"channelId", small}}}}});
  ASSERT_TRUE(
      eventually(server, [&](const ServerStats& s) { return subscribers(s, big) == 1 && subscribers(s, small) == 1; }));
  // The client reads nothing while 60 frames of 1 MiB come: the socket fills, the queue too.
  constexpr int kFrames = 60;
  std::string frame(1 << 20, 'f');
  for (int i = 0; i < kFrames; ++i) {
    std::memcpy(frame.data(), &i, sizeof i);
    server.publish(big, static_cast<std::uint64_t>(i), frame);
  }
  server.publish(small, 1000, "pose");
  std::set<int> got;
  int small_after = -1;  // how many frames had arrived when the pose did
  while (auto m = c.next_message(3s)) {
    if (m->subscription() == 2) {
      small_after = static_cast<int>(got.size());
      EXPECT_EQ(m->payload(), "pose");
    } else {
      int i = 0;
      std::memcpy(&i, m->payload().data(), sizeof i);
      got.insert(i);
    }
    if (got.count(kFrames - 1) && small_after >= 0) break;
  }
  const auto st = channel(server.stats(), big);
  EXPECT_GT(st.dropped, 0u);
  EXPECT_EQ(got.size() + st.dropped, static_cast<std::size_t>(kFrames)) << "every frame is sent or counted as dropped";
  EXPECT_TRUE(got.count(kFrames - 1)) << "the newest frame is kept";
  ASSERT_GE(small_after, 0) << "the pose came";
  EXPECT_LT(small_after, static_cast<int>(got.size())) << "the pose did not wait for the queued frames";
}

// A client that never reads is disconnected once its socket has taken nothing for the stall
// timeout; a client beside it goes on receiving; 100 clients that come and go change nothing.
TEST(WsServer, AClientThatNeverReadsIsDroppedAndOthersAreNotHeldUp) {
  auto o = local();
  o.stall_timeout_s = 0.5;
  WsServer server(o);
  const auto big = server.add_channel({"frames", "cdr", "x", "", "omgidl"});
  Client stuck(server.port()), reader(server.port());
  const nlohmann::json sub{{"op", "subscribe"}, {"subscriptions", {{{"id", 1}, {"channelId", big}}}}};
  stuck.send(sub);
  reader.send(sub);
  ASSERT_TRUE(eventually(server, [&](const ServerStats& s) { return subscribers(s, big) == 2; }));
  std::string frame(1 << 20, 'f');
  int got = 0;
  const auto deadline = std::chrono::steady_clock::now() + 20s;
  while (server.stats().stalled == 0 && std::chrono::steady_clock::now() < deadline) {
    server.publish(big, 1, frame);
    if (reader.next_message(20ms)) ++got;  // the reader keeps up, one frame at a time
  }
  ASSERT_EQ(server.stats().stalled, 1u) << "the client that reads nothing is let go";
  EXPECT_TRUE(eventually(server, [&](const ServerStats& s) { return s.clients == 1; }));
  server.publish(big, 2, "after");
  EXPECT_TRUE(receives(reader, "after"));
  EXPECT_GT(got, 0);

  for (int i = 0; i < 100; ++i) {
    Client c(server.port());
    ASSERT_TRUE(c.next_op("advertise")) << "cycle " << i;
  }
  EXPECT_TRUE(eventually(server, [&](const ServerStats& s) { return s.clients == 1; }));
  server.publish(big, 3, "still");
  EXPECT_TRUE(receives(reader, "still"));
  EXPECT_EQ(server.stats().connections, 102u);
  EXPECT_GT(server.stats().latency_samples, 0u);
}

TEST(WsServer, ServesThePageAndRefusesOtherSubprotocols) {
  WsServer server(local());
  namespace http = boost::beast::http;
  auto get = [&](const std::string& target) {
    boost::asio::io_context io;
    boost::asio::ip::tcp::socket s(io);
    s.connect({boost::asio::ip::make_address("127.0.0.1"), server.port()});
    http::request<http::empty_body> req{http::verb::get, target, 11};
    req.set(http::field::host, "127.0.0.1");
    http::write(s, req);
    boost::beast::flat_buffer b;
    http::response<http::string_body> res;
    http::read(s, b, res);
    return res;
  };
  auto page = get("/");
  EXPECT_EQ(page.result_int(), 200);
  EXPECT_NE(page.body().find("<canvas"), std::string::npos);
  EXPECT_EQ(get("/other").result_int(), 404);
  EXPECT_THROW(Client(server.port(), "some.other.v1"), std::exception);
  EXPECT_EQ(server.stats().http_requests, 2u);
}

TEST(WsServer, BindAddressTakesAddressesAndInterfaceNames) {
  EXPECT_EQ(bind_address("127.0.0.1"), "127.0.0.1");
  EXPECT_EQ(bind_address("::1"), "::1");
  EXPECT_EQ(bind_address("lo"), "127.0.0.1");
  try {
    bind_address("no-such-if0", "--address");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("--address no-such-if0"), std::string::npos) << e.what();
  }
  auto o = local();
  o.address = "127.0.0.1";
  WsServer a(o);
  o.port = a.port();
  EXPECT_THROW(WsServer b(o), Error);  // the port is taken
}

}  // namespace
}  // namespace swarm::view
