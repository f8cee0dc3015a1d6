#include "web_server.hpp"

#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/strand.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>

#include <deque>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <vector>

namespace autodrone::view {

namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
namespace net = boost::asio;
using tcp = net::ip::tcp;

struct WsSession;

// Everything below runs on the one server thread, except the public entry
// points, which post to it.
struct WebServer::Impl {
  WebServerDef def;
  net::io_context ioc{1};
  tcp::acceptor acceptor{ioc};
  std::thread thread;
  std::uint64_t next_session = 1;
  std::map<std::uint64_t, std::weak_ptr<WsSession>> sessions;
  mutable std::mutex stats_mutex;
  WebStats stats;

  void accept();
  template <class F>
  void count(F&& f) {
    std::lock_guard lock(stats_mutex);
    f(stats);
  }
};

// One browser's WebSocket: a queue of text messages and one waiting frame.
struct WsSession : std::enable_shared_from_this<WsSession> {
  WebServer::Impl& server;
  std::uint64_t id;
  websocket::stream<beast::tcp_stream> ws;
  beast::flat_buffer in;
  std::deque<std::shared_ptr<const std::string>> texts;
  std::size_t queued_bytes = 0;
  std::shared_ptr<const std::string> frame;  // the latest frame not yet written
  std::shared_ptr<const std::string> writing;
  bool open = false, closing = false;

  WsSession(WebServer::Impl& s, std::uint64_t session, tcp::socket&& socket) : server(s), id(session), ws(std::move(socket)) {}

  void start(http::request<http::string_body> req) {
    ws.set_option(websocket::stream_base::timeout::suggested(beast::role_type::server));
    ws.read_message_max(1 << 20);  // a browser sends commands, not bulk data
    ws.async_accept(req, [self = shared_from_this()](beast::error_code ec) {
      if (ec) return;
      self->open = true;
      self->server.sessions[self->id] = self;
      self->server.count([](WebStats& st) { ++st.sessions_opened, ++st.sessions_open; });
      if (self->server.def.on_session) self->server.def.on_session(self->id, true);
      self->read();
    });
  }

  void read() {
    ws.async_read(in, [self = shared_from_this()](beast::error_code ec, std::size_t) {
      if (ec) return self->closed();
      std::string msg = beast::buffers_to_string(self->in.data());
      self->in.consume(self->in.size());
      if (self->server.def.on_message) self->server.def.on_message(self->id, std::move(msg));
      self->read();
    });
  }

  void closed() {
    if (!open) return;
    open = false;
    server.sessions.erase(id);
    server.count([](WebStats& st) { --st.sessions_open; });
    if (server.def.on_session) server.def.on_session(id, false);
  }

  void queue_text(std::shared_ptr<const std::string> text) {
    if (!open || closing) return;
    queued_bytes += text->size();
    texts.push_back(std::move(text));
    if (queued_bytes > server.def.max_queued_bytes) {
      // A browser that reads nothing: close it rather than hold its backlog.
      closing = true;
      texts.clear();
      frame.reset();
      server.count([](WebStats& st) { ++st.slow_sessions_closed; });
      beast::get_lowest_layer(ws).cancel();
      beast::get_lowest_layer(ws).close();
      return;
    }
    pump();
  }

  void queue_frame(std::shared_ptr<const std::string> f) {
    if (!open || closing) return;
    if (frame) server.count([](WebStats& st) { ++st.frames_dropped; });
    frame = std::move(f);
    pump();
  }

  // Writes the next message: texts first (in order), then the latest frame.
  void pump() {
    if (writing || !open || closing) return;
    bool binary = false;
    if (!texts.empty()) {
      writing = std::move(texts.front());
      texts.pop_front();
      queued_bytes -= writing->size();
    } else if (frame) {
      writing = std::move(frame);
      frame.reset();
      binary = true;
    } else {
      return;
    }
    ws.binary(binary);
    ws.async_write(net::buffer(*writing), [self = shared_from_this(), binary](beast::error_code ec, std::size_t bytes) {
      self->writing.reset();
      if (ec) return self->closed();
      self->server.count([&](WebStats& st) {
        if (binary) ++st.frames_sent, st.frame_bytes_sent += bytes;
        else ++st.texts_sent;
      });
      self->pump();
    });
  }
};

// One HTTP connection: serves the assets, or hands a WebSocket upgrade on.
struct HttpSession : std::enable_shared_from_this<HttpSession> {
  WebServer::Impl& server;
  beast::tcp_stream stream;
  beast::flat_buffer buffer;
  http::request<http::string_body> req;
  std::shared_ptr<http::response<http::string_body>> res;

  HttpSession(WebServer::Impl& s, tcp::socket&& socket) : server(s), stream(std::move(socket)) {}

  void read() {
    req = {};
    stream.expires_after(std::chrono::seconds(30));
    http::async_read(stream, buffer, req, [self = shared_from_this()](beast::error_code ec, std::size_t) {
      if (ec) return;
      self->server.count([](WebStats& st) { ++st.http_requests; });
      if (websocket::is_upgrade(self->req)) {
        if (self->req.target() != "/ws") return self->respond(http::status::not_found, "text/plain", "WebSocket is at /ws\n");
        stream_to_ws(self);
        return;
      }
      self->serve();
    });
  }

  static void stream_to_ws(const std::shared_ptr<HttpSession>& self) {
    self->stream.expires_never();
    auto ws = std::make_shared<WsSession>(self->server, self->server.next_session++, self->stream.release_socket());
    ws->start(std::move(self->req));
  }

  void serve() {
    if (req.method() != http::verb::get && req.method() != http::verb::head)
      return respond(http::status::method_not_allowed, "text/plain", "only GET\n");
    std::string path(req.target());
    if (const auto q = path.find('?'); q != std::string::npos) path.resize(q);
    const auto it = server.def.assets.find(path == "/" ? "/index.html" : path);
    if (it == server.def.assets.end()) return respond(http::status::not_found, "text/plain", "not found: " + path + "\n");
    respond(http::status::ok, it->second.content_type, it->second.body);
  }

  void respond(http::status status, const std::string& type, std::string body) {
    res = std::make_shared<http::response<http::string_body>>(status, req.version());
    res->set(http::field::server, "autodrone-view");
    res->set(http::field::content_type, type);
    res->set(http::field::cache_control, "no-store");
    res->keep_alive(req.keep_alive());
    if (req.method() != http::verb::head) res->body() = std::move(body);
    res->prepare_payload();
    http::async_write(stream, *res, [self = shared_from_this()](beast::error_code ec, std::size_t) {
      if (ec) return;
      if (!self->res->keep_alive()) {
        beast::error_code ignored;
        self->stream.socket().shutdown(tcp::socket::shutdown_send, ignored);
        return;
      }
      self->read();
    });
  }
};

void WebServer::Impl::accept() {
  acceptor.async_accept(net::make_strand(ioc), [this](beast::error_code ec, tcp::socket socket) {
    if (ec == net::error::operation_aborted) return;
    if (!ec) std::make_shared<HttpSession>(*this, std::move(socket))->read();
    accept();
  });
}

WebServer::WebServer(WebServerDef def) : impl_(std::make_unique<Impl>()) {
  impl_->def = std::move(def);
  beast::error_code ec;
  const tcp::endpoint at(net::ip::make_address("127.0.0.1"), impl_->def.port);
  impl_->acceptor.open(at.protocol(), ec);
  if (!ec) impl_->acceptor.set_option(net::socket_base::reuse_address(true), ec);
  if (!ec) impl_->acceptor.bind(at, ec);
  if (!ec) impl_->acceptor.listen(net::socket_base::max_listen_connections, ec);
  if (ec) throw std::runtime_error("cannot listen on 127.0.0.1:" + std::to_string(impl_->def.port) + ": " + ec.message());
  impl_->accept();
  impl_->thread = std::thread([this] { impl_->ioc.run(); });
}

WebServer::~WebServer() {
  net::post(impl_->ioc, [this] {
    beast::error_code ignored;
    impl_->acceptor.close(ignored);
    for (auto& [id, weak] : impl_->sessions)
      if (auto s = weak.lock()) beast::get_lowest_layer(s->ws).close();
    impl_->ioc.stop();
  });
  if (impl_->thread.joinable()) impl_->thread.join();
}

std::uint16_t WebServer::port() const { return impl_->acceptor.local_endpoint().port(); }

void WebServer::publish_frame(std::string frame) {
  auto shared = std::make_shared<const std::string>(std::move(frame));
  impl_->count([](WebStats& st) { ++st.frames_published; });
  net::post(impl_->ioc, [this, shared] {
    for (auto& [id, weak] : impl_->sessions)
      if (auto s = weak.lock()) s->queue_frame(shared);
  });
}

void WebServer::broadcast(std::string text) {
  auto shared = std::make_shared<const std::string>(std::move(text));
  net::post(impl_->ioc, [this, shared] {
    for (auto& [id, weak] : impl_->sessions)
      if (auto s = weak.lock()) s->queue_text(shared);
  });
}

void WebServer::send(std::uint64_t session, std::string text) {
  auto shared = std::make_shared<const std::string>(std::move(text));
  net::post(impl_->ioc, [this, session, shared] {
    const auto it = impl_->sessions.find(session);
    if (it != impl_->sessions.end())
      if (auto s = it->second.lock()) s->queue_text(shared);
  });
}

WebStats WebServer::stats() const {
  std::lock_guard lock(impl_->stats_mutex);
  return impl_->stats;
}

}  // namespace autodrone::view
