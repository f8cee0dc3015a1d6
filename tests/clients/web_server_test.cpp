#include "web_server.hpp"

#include "frame.hpp"

#include <boost/asio/connect.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <mutex>
#include <thread>

namespace av = autodrone::view;
namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
namespace net = boost::asio;
using tcp = net::ip::tcp;
using namespace std::chrono_literals;

namespace {

av::WebServerDef def_with_page() {
  av::WebServerDef d;
  d.port = 0;
  d.assets["/index.html"] = {"text/html", "<h1>view</h1>"};
  d.assets["/view.js"] = {"text/javascript", "'use strict';"};
  return d;
}

http::response<http::string_body> get(std::uint16_t port, const std::string& target) {
  net::io_context ioc;
  tcp::socket s(ioc);
  s.connect({net::ip::make_address("127.0.0.1"), port});
  http::request<http::string_body> req{http::verb::get, target, 11};
  req.set(http::field::host, "127.0.0.1");
  http::write(s, req);
  beast::flat_buffer buf;
  http::response<http::string_body> res;
  http::read(s, buf, res);
  return res;
}

struct WsClient {
  net::io_context ioc;
  websocket::stream<tcp::socket> ws{ioc};
  explicit WsClient(std::uint16_t port, const std::string& target = "/ws") {
    ws.next_layer().connect({net::ip::make_address("127.0.0.1"), port});
    ws.handshake("127.0.0.1", target);
  }
  // The next message, and whether it was binary.
  std::pair<std::string, bool> read() {
    beast::flat_buffer buf;
    ws.read(buf);
    return {beast::buffers_to_string(buf.data()), ws.got_binary()};
  }
};

template <class F>
bool eventually(F&& f, std::chrono::milliseconds within = 5s) {
  const auto until = std::chrono::steady_clock::now() + within;
  while (!f()) {
    if (std::chrono::steady_clock::now() > until) return false;
    std::this_thread::sleep_for(5ms);
  }
  return true;
}

}  // namespace

TEST(WebServer, ServesThePageOnLoopbackAndRefusesWhatItDoesNotHave) {
  av::WebServer web(def_with_page());
  ASSERT_GT(web.port(), 0);
  const auto index = get(web.port(), "/");
  EXPECT_EQ(index.result(), http::status::ok);
  EXPECT_EQ(index.body(), "<h1>view</h1>");
  EXPECT_EQ(index[http::field::content_type], "text/html");
  EXPECT_EQ(get(web.port(), "/view.js?v=2").body(), "'use strict';");
  const auto missing = get(web.port(), "/secret");
  EXPECT_EQ(missing.result(), http::status::not_found);
  // A second server cannot take the same port: a clear error naming it.
  av::WebServerDef again = def_with_page();
  again.port = web.port();
  try {
    av::WebServer clash(std::move(again));
    FAIL() << "two servers on one port";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("127.0.0.1:" + std::to_string(web.port())), std::string::npos) << e.what();
  }
}

TEST(WebServer, ASessionGetsTextsAndFramesAndItsMessagesComeBack) {
  std::mutex m;
  std::vector<std::pair<std::uint64_t, std::string>> got;
  std::atomic<int> opened{0}, closed{0};
  av::WebServerDef d = def_with_page();
  d.on_message = [&](std::uint64_t s, std::string msg) {
    std::lock_guard lock(m);
    got.emplace_back(s, std::move(msg));
  };
  d.on_session = [&](std::uint64_t, bool open) { (open ? opened : closed)++; };
  av::WebServer web(std::move(d));
  {
    WsClient c(web.port());
    ASSERT_TRUE(eventually([&] { return opened == 1; }));
    web.broadcast(R"({"op":"world"})");
    web.publish_frame(av::encode_frame(1, {}, {}, {}));
    const auto [text, text_binary] = c.read();
    EXPECT_EQ(text, R"({"op":"world"})");
    EXPECT_FALSE(text_binary);
    const auto [frame, frame_binary] = c.read();
    EXPECT_TRUE(frame_binary);
    EXPECT_EQ(frame.size(), av::kFrameHeaderBytes);
    c.ws.text(true);
    c.ws.write(net::buffer(std::string(R"({"op":"command","command":"pause"})")));
    ASSERT_TRUE(eventually([&] { std::lock_guard lock(m); return got.size() == 1; }));
    EXPECT_EQ(got[0].second, R"({"op":"command","command":"pause"})");
    web.send(got[0].first, "for you");
    EXPECT_EQ(c.read().first, "for you");
    c.ws.close(websocket::close_code::normal);
  }
  EXPECT_TRUE(eventually([&] { return closed == 1; }));
  EXPECT_EQ(web.stats().sessions_open, 0u);
  EXPECT_EQ(web.stats().frames_sent, 1u);
}

TEST(WebServer, ASlowPageGetsTheLatestFrameNotAQueue) {
  av::WebServer web(def_with_page());
  WsClient c(web.port());
  ASSERT_TRUE(eventually([&] { return web.stats().sessions_open == 1; }));
  // Large frames published far faster than a page that is not reading can take them.
  const std::vector<av::FrameDrone> drones(10000);
  for (std::uint32_t k = 0; k < 300; ++k) web.publish_frame(av::encode_frame(k, {}, drones, {}));
  // One frame may be on its way and one waiting; every other was sent or dropped.
  ASSERT_TRUE(eventually([&] { return web.stats().frames_sent + web.stats().frames_dropped >= 298; }));
  // The page reads on: what reaches it is a few frames, ending with the last one published.
  std::uint32_t last = 0;
  int read = 0;
  while (last != 299 && read < 300) {
    const auto [bytes, binary] = c.read();
    ASSERT_TRUE(binary);
    av::FrameStatus s;
    std::vector<av::FrameDrone> d;
    std::vector<av::FrameObstacle> o;
    ASSERT_TRUE(av::decode_frame(bytes, last, s, d, o));
    ++read;
  }
  EXPECT_LT(read, 100);
  EXPECT_GT(web.stats().frames_dropped, 200u);
  EXPECT_EQ(last, 299u);
}

TEST(WebServer, APageThatNeverReadsIsClosedOnceItsTextBacklogIsFullAndOthersGoOn) {
  av::WebServerDef d = def_with_page();
  d.max_queued_bytes = 1 << 20;
  av::WebServer web(std::move(d));
  WsClient stuck(web.port());
  ASSERT_TRUE(eventually([&] { return web.stats().sessions_open == 1; }));
  const std::string big(100000, 'x');
  for (int k = 0; k < 200; ++k) web.broadcast(big);  // 20 MB: more than the socket buffers and the backlog hold
  ASSERT_TRUE(eventually([&] { return web.stats().slow_sessions_closed == 1; }, 10s));
  EXPECT_TRUE(eventually([&] { return web.stats().sessions_open == 0; }));
  WsClient fresh(web.port());
  ASSERT_TRUE(eventually([&] { return web.stats().sessions_open == 1; }));
  web.broadcast("hello");
  EXPECT_EQ(fresh.read().first, "hello");
  EXPECT_EQ(get(web.port(), "/").result(), http::status::ok);
}

TEST(WebServer, AWebSocketAnywhereButSlashWsIsRefused) {
  av::WebServer web(def_with_page());
  EXPECT_THROW(WsClient(web.port(), "/other"), boost::system::system_error);
}
