#pragma once
// The view's web side: an HTTP server on 127.0.0.1 that serves the page's
// files and one WebSocket endpoint (/ws), built on Boost.Beast. It knows no
// DDS and no simulation: the caller publishes frames and messages, and reads
// what the browsers send.
//
// Frames are latest-only: a session writes one frame at a time, and a frame
// that arrives while the previous one is still being written replaces the
// waiting one (counted as dropped), so a slow browser gets fewer frames, never
// a growing queue. Text messages are queued in order (they are small and each
// one matters); a session whose text queue passes `max_queued_bytes` is closed.
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>

namespace autodrone::view {

/// The page's files: URL path ("/", "/view.js", ...) to content type and body.
struct Asset {
  std::string content_type;
  std::string body;
};
using Assets = std::map<std::string, Asset>;

struct WebServerDef {
  std::uint16_t port = 8080;        ///< 0: any free port (see WebServer::port)
  Assets assets;
  std::size_t max_queued_bytes = 16u << 20;  ///< per session, text messages waiting
  /// Called on the server's thread for each text message a browser sends, with its session id.
  std::function<void(std::uint64_t session, std::string message)> on_message;
  /// Called on the server's thread when a session opens or closes.
  std::function<void(std::uint64_t session, bool open)> on_session;
};

/// Counters since the start, summed over sessions.
struct WebStats {
  std::uint64_t sessions_opened = 0, sessions_open = 0;
  std::uint64_t frames_published = 0;  ///< publish_frame calls
  std::uint64_t frames_sent = 0;       ///< frames written to a browser
  std::uint64_t frames_dropped = 0;    ///< frames replaced before they were written
  std::uint64_t frame_bytes_sent = 0;
  std::uint64_t texts_sent = 0;
  std::uint64_t http_requests = 0;
  std::uint64_t slow_sessions_closed = 0;
};

class WebServer {
 public:
  /// Binds 127.0.0.1:port and starts serving on a thread of its own.
  /// Throws std::runtime_error naming the port if it cannot listen.
  explicit WebServer(WebServerDef def);
  ~WebServer();
  WebServer(const WebServer&) = delete;
  WebServer& operator=(const WebServer&) = delete;

  /// The port it listens on (the one asked for, or the one chosen for 0).
  std::uint16_t port() const;
  /// Sends a binary frame to every open session, latest-only (thread-safe).
  void publish_frame(std::string frame);
  /// Sends a text message to every open session (thread-safe).
  void broadcast(std::string text);
  /// Sends a text message to one session, if it is still open (thread-safe).
  void send(std::uint64_t session, std::string text);
  /// A copy of the counters (thread-safe).
  WebStats stats() const;

  struct Impl;  ///< opaque: the sessions and the server thread

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace autodrone::view
