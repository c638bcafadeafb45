#pragma once
// The live view's web server (civetweb, Debian's libcivetweb-dev): the page's files from the
// binary (assets.hpp), GET /state.json (the newest message of each kind, for scripts), and a
// WebSocket at /ws that gets every message broadcast(), plus the newest of each kind on
// connecting. Nothing is read from disk and nothing but these paths is served; only GET (and
// HEAD) are answered.

#include <atomic>
#include <cstdint>
#include <map>
#include <mutex>
#include <set>
#include <string>

#include "orcamesh/observe/live.hpp"

struct mg_context;
struct mg_connection;

namespace orcamesh::liveview {

struct ServerCounters {
  std::uint64_t http_requests = 0;      ///< requests answered (assets, state, 404/405)
  std::uint64_t websocket_clients = 0;  ///< WebSocket connections accepted so far
  std::uint64_t messages_sent = 0;      ///< WebSocket messages written
  std::uint64_t send_failures = 0;      ///< writes civetweb refused (a client that went away)
};

class HttpServer {
 public:
  /// Listens on `listen` with `threads` worker threads (>= 2; each open WebSocket holds one, so
  /// threads - 1 browsers at once). Throws std::runtime_error with
  /// civetweb's reason when it cannot (address in use, not an address of this host, no
  /// WebSocket support in the library).
  HttpServer(const observe::ListenAddress& listen, int threads);
  /// Stops the server: every connection closed, no handler running after it returns.
  ~HttpServer();
  HttpServer(const HttpServer&) = delete;
  HttpServer& operator=(const HttpServer&) = delete;

  /// Sends `text` (one JSON document) to every WebSocket client and keeps it as the newest
  /// message of `kind`. Blocks while a client's socket is full (loopback: briefly).
  void broadcast(const std::string& kind, const std::string& text);
  /// WebSocket clients connected now.
  std::size_t clients() const;
  ServerCounters counters() const;

 private:
  static int on_request(mg_connection* conn, void* self);
  static void on_ready(mg_connection* conn, void* self);
  static int on_data(mg_connection* conn, int flags, char* data, std::size_t size, void* self);
  static void on_close(const mg_connection* conn, void* self);
  int answer(mg_connection* conn);
  std::string state_json() const;
  void send(mg_connection* conn, const std::string& text);

  mg_context* ctx_ = nullptr;
  mutable std::mutex mutex_;  // clients_ and latest_; held while writing to the clients
  std::set<mg_connection*> clients_;
  std::map<std::string, std::string> latest_;
  std::atomic<std::uint64_t> http_requests_{0}, websocket_clients_{0}, messages_sent_{0}, send_failures_{0};
};

}  // namespace orcamesh::liveview
