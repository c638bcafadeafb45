#include "orcamesh/liveview/http_server.hpp"

#include <cstring>
#include <stdexcept>
#include <vector>

#include <civetweb.h>

#include "orcamesh/liveview/assets.hpp"

namespace orcamesh::liveview {

namespace {

constexpr unsigned kWebSocketFeature = 16;  // MG_FEATURES_WEBSOCKET in civetweb.h

int send_body(mg_connection* conn, int status, const char* content_type, std::string_view body, bool head) {
  mg_printf(conn,
            "HTTP/1.1 %d %s\r\nContent-Type: %s\r\nContent-Length: %zu\r\nCache-Control: no-store\r\n"
            "X-Content-Type-Options: nosniff\r\nConnection: close\r\n\r\n",
            status, mg_get_response_code_text(conn, status), content_type, body.size());
  if (!head) mg_write(conn, body.data(), body.size());
  return status;
}

}  // namespace

HttpServer::HttpServer(const observe::ListenAddress& listen, int threads) {
  if (threads < 2) throw std::invalid_argument("HttpServer: threads must be >= 2");
  if (mg_check_feature(kWebSocketFeature) == 0)
    throw std::runtime_error("the civetweb library was built without WebSocket support");
  mg_init_library(0);
  const std::string ports = listen.text();
  const std::string threads_text = std::to_string(threads);
  // No document_root: civetweb serves no file, only the handlers below. The page sends nothing
  // on its WebSocket: after 5 s without a frame from it civetweb pings it (the browser answers),
  // and a write blocked 5 s on a client that stopped reading fails (send_failures).
  const char* options[] = {"listening_ports", ports.c_str(), "num_threads", threads_text.c_str(),
                           "request_timeout_ms", "10000", "enable_keep_alive", "no",
                           "websocket_timeout_ms", "5000", "enable_websocket_ping_pong", "yes", nullptr};
  mg_callbacks callbacks;
  std::memset(&callbacks, 0, sizeof callbacks);
  mg_init_data init{&callbacks, this, options};
  char error_text[256] = "";
  unsigned error_code = 0;
  mg_error_data error{&error_code, error_text, sizeof error_text};
  ctx_ = mg_start2(&init, &error);
  if (ctx_ == nullptr) {
    mg_exit_library();
    throw std::runtime_error("cannot listen on " + ports + ": " + (error_text[0] ? error_text : "civetweb refused"));
  }
  mg_set_websocket_handler(ctx_, "/ws", nullptr, &HttpServer::on_ready, &HttpServer::on_data, &HttpServer::on_close,
                           this);
  mg_set_request_handler(ctx_, "/", &HttpServer::on_request, this);
}

HttpServer::~HttpServer() {
  mg_stop(ctx_);  // joins every civetweb thread; on_close ran for every client
  mg_exit_library();
}

int HttpServer::on_request(mg_connection* conn, void* self) { return static_cast<HttpServer*>(self)->answer(conn); }

int HttpServer::answer(mg_connection* conn) {
  ++http_requests_;
  const mg_request_info* ri = mg_get_request_info(conn);
  const bool head = std::strcmp(ri->request_method, "HEAD") == 0;
  if (!head && std::strcmp(ri->request_method, "GET") != 0)
    return send_body(conn, 405, "text/plain; charset=utf-8", "only GET and HEAD\n", false);
  const std::string_view path = ri->local_uri ? ri->local_uri : "";
  if (path == "/state.json") return send_body(conn, 200, "application/json", state_json(), head);
  if (const Asset* a = find_asset(path)) {
    const std::string type(a->content_type);
    return send_body(conn, 200, type.c_str(), a->body, head);
  }
  return send_body(conn, 404, "text/plain; charset=utf-8", "not found\n", head);
}

std::string HttpServer::state_json() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::string out = "{";
  for (const auto& [kind, text] : latest_) {
    if (out.size() > 1) out += ",";
    out += "\"" + kind + "\":" + text;
  }
  return out + "}";
}

void HttpServer::send(mg_connection* conn, const std::string& text) {
  if (mg_websocket_write(conn, MG_WEBSOCKET_OPCODE_TEXT, text.data(), text.size()) > 0)
    ++messages_sent_;
  else
    ++send_failures_;
}

void HttpServer::on_ready(mg_connection* conn, void* self) {
  auto* s = static_cast<HttpServer*>(self);
  std::lock_guard<std::mutex> lock(s->mutex_);
  s->clients_.insert(conn);
  ++s->websocket_clients_;
  for (const auto& [kind, text] : s->latest_) s->send(conn, text);
}

int HttpServer::on_data(mg_connection*, int flags, char*, std::size_t, void*) {
  // The page sends nothing; a close frame ends the connection, anything else is ignored.
  return (flags & 0xf) == MG_WEBSOCKET_OPCODE_CONNECTION_CLOSE ? 0 : 1;
}

void HttpServer::on_close(const mg_connection* conn, void* self) {
  auto* s = static_cast<HttpServer*>(self);
  std::lock_guard<std::mutex> lock(s->mutex_);  // never while broadcast() writes to it
  s->clients_.erase(const_cast<mg_connection*>(conn));
}

void HttpServer::broadcast(const std::string& kind, const std::string& text) {
  std::lock_guard<std::mutex> lock(mutex_);
  latest_[kind] = text;
  for (mg_connection* c : clients_) send(c, text);
}

std::size_t HttpServer::clients() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return clients_.size();
}

ServerCounters HttpServer::counters() const {
  return ServerCounters{http_requests_.load(), websocket_clients_.load(), messages_sent_.load(), send_failures_.load()};
}

}  // namespace orcamesh::liveview
