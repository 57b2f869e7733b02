#include <afford/viewer/ws_server.hpp>

#include <algorithm>
#include <atomic>
#include <deque>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <optional>
#include <sstream>
#include <thread>
#include <utility>  // before Boost 1.74's asio: its awaitable.hpp uses std::exchange

#include <fmt/format.h>
#include <boost/asio.hpp>
#include <boost/beast.hpp>
#include <boost/beast/websocket.hpp>

#include <afford/core/log.hpp>

namespace afford::viewer {
namespace {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
using tcp = asio::ip::tcp;
namespace fs = std::filesystem;

// Beyond this many bytes waiting for a client, an older frame of a stream with a newer one waiting
// goes (a 640x480 cloud is 3.7 MB: one cloud waits, not several).
constexpr std::size_t kCoalesceBytes = 1u << 20;
// The kernel's send buffer of a client's socket (it doubles what is asked; Linux's default grows
// to 4 MB, more than a cloud).
constexpr int kSocketSendBufferBytes = 256 << 10;

// Files larger than this are not served (the page's scripts and meshes are a few MB).
constexpr std::uintmax_t kMaxStaticFileBytes = 64u << 20;

std::string content_type(const fs::path& p) {
  const auto ext = p.extension().string();
  if (ext == ".html") return "text/html; charset=utf-8";
  if (ext == ".js" || ext == ".mjs") return "text/javascript; charset=utf-8";
  if (ext == ".css") return "text/css; charset=utf-8";
  if (ext == ".json" || ext == ".map") return "application/json";
  if (ext == ".png") return "image/png";
  if (ext == ".svg") return "image/svg+xml";
  if (ext == ".urdf" || ext == ".xml") return "application/xml";
  if (ext == ".wasm") return "application/wasm";
  return "application/octet-stream";
}

// The file a request path names below root; nullopt for anything outside it (.., links out).
std::optional<fs::path> file_below(const std::string& root, std::string_view target) {
  if (root.empty()) return std::nullopt;
  std::string path(target.substr(0, target.find('?')));
  if (path.empty() || path[0] != '/' || path.find("..") != std::string::npos) return std::nullopt;
  if (path.back() == '/') path += "index.html";
  std::error_code ec;
  const fs::path base = fs::canonical(root, ec);
  if (ec) return std::nullopt;
  const fs::path file = fs::weakly_canonical(base / path.substr(1), ec);
  if (ec || file.string().rfind(base.string() + "/", 0) != 0) return std::nullopt;
  if (!fs::is_regular_file(file, ec) || fs::file_size(file, ec) > kMaxStaticFileBytes)
    return std::nullopt;
  return file;
}

}  // namespace

std::optional<std::size_t> frame_to_drop(const std::vector<std::optional<uint32_t>>& streams,
                                         std::size_t first, bool superseded_only) {
  std::optional<std::size_t> oldest;
  for (std::size_t i = first; i < streams.size(); ++i) {
    if (!streams[i]) continue;
    if (!oldest) oldest = i;
    for (std::size_t k = i + 1; k < streams.size(); ++k)
      if (streams[k] == streams[i]) return i;
  }
  return superseded_only ? std::nullopt : oldest;
}

// Handlers hold the Impl by plain pointer: it outlives the io thread (~WsServer joins it first).
struct WsServer::Impl {
  class Session;
  ServerOptions options;
  ServerHandlers handlers;
  asio::io_context ioc;
  tcp::acceptor acceptor{ioc};
  std::thread thread;
  std::map<ClientId, std::weak_ptr<Session>> sessions;  // io thread only
  ClientId next_client = 1;
  mutable std::mutex counters_mutex;
  std::map<ClientId, ClientCounters> counters;

  void accept();
  void serve_http(std::shared_ptr<beast::tcp_stream> stream);
  using Response = http::response<http::string_body>;
  std::shared_ptr<Response> respond(const http::request<http::string_body>& req);
  /// stream: the subscription of a droppable data frame; nullopt for control messages.
  void push(ClientId id, std::string bytes, bool binary, std::optional<uint32_t> stream);
  void count(ClientId id, bool sent) {
    std::lock_guard lock(counters_mutex);
    (sent ? counters[id].data_sent : counters[id].data_dropped) += 1;
  }
};

// One WebSocket client: reads its requests, writes its queue one message at a time.
class WsServer::Impl::Session : public std::enable_shared_from_this<Session> {
 public:
  Session(Impl* server, tcp::socket socket, ClientId id)
      : server_(server), ws_(std::move(socket)), id_(id) {}

  void start(http::request<http::string_body> req, bool with_subprotocol) {
    ws_.set_option(websocket::stream_base::timeout::suggested(beast::role_type::server));
    ws_.auto_fragment(false);  // a cloud in one frame: fewer writes
    ws_.set_option(
        websocket::stream_base::decorator([with_subprotocol](websocket::response_type& r) {
          if (with_subprotocol) r.set(http::field::sec_websocket_protocol, kSubprotocol);
          r.set(http::field::server, "afford-viewer");
        }));
    ws_.async_accept(req, [self = shared_from_this()](beast::error_code ec) {
      if (ec) return;
      self->server_->sessions[self->id_] = self;
      if (self->server_->handlers.on_open) self->server_->handlers.on_open(self->id_);
      self->read();
    });
  }

  // On the io thread: a data frame beyond the queue's bounds drops a waiting one (frame_to_drop).
  // Beyond kCoalesceBytes, big frames (clouds) wait only as the newest of their stream: a client
  // that draws slower than they come gets the latest one next, not the one that waited longest.
  void push(std::string bytes, bool binary, std::optional<uint32_t> stream) {
    queue_.push_back(Out{std::move(bytes), binary, stream});
    std::size_t frames = 0, bytes_queued = 0;
    for (const auto& o : queue_) {
      if (!o.stream) continue;
      ++frames;
      bytes_queued += o.bytes.size();
    }
    const auto& opt = server_->options;
    for (;;) {
      const bool over = frames > opt.max_queued_frames || bytes_queued > opt.max_queued_bytes;
      if (!over && bytes_queued <= kCoalesceBytes) break;
      const auto dropped = drop(/*superseded_only=*/!over);
      if (!dropped) break;
      --frames;
      bytes_queued -= *dropped;
      server_->count(id_, false);
    }
    if (!writing_) write();
  }

 private:
  struct Out {
    std::string bytes;
    bool binary;
    std::optional<uint32_t> stream;  // a data frame's subscription; none: never dropped
  };

  // Drops a waiting data frame (frame_to_drop); its size, nullopt when there is none.
  std::optional<std::size_t> drop(bool superseded_only) {
    std::vector<std::optional<uint32_t>> streams;
    streams.reserve(queue_.size());
    for (const auto& o : queue_) streams.push_back(o.stream);
    const auto victim = frame_to_drop(streams, writing_ ? 1 : 0, superseded_only);
    if (!victim) return std::nullopt;
    const auto it = queue_.begin() + static_cast<std::ptrdiff_t>(*victim);
    const std::size_t n = it->bytes.size();
    queue_.erase(it);
    return n;
  }

  void read() {
    ws_.async_read(buffer_, [self = shared_from_this()](beast::error_code ec, std::size_t) {
      if (ec) return self->closed();
      if (self->ws_.got_text() && self->server_->handlers.on_text)
        self->server_->handlers.on_text(self->id_, beast::buffers_to_string(self->buffer_.data()));
      self->buffer_.consume(self->buffer_.size());
      self->read();
    });
  }

  void write() {
    if (queue_.empty()) return;
    writing_ = true;
    ws_.binary(queue_.front().binary);
    ws_.async_write(asio::buffer(queue_.front().bytes),
                    [self = shared_from_this()](beast::error_code ec, std::size_t) {
                      self->writing_ = false;
                      if (ec) return self->closed();
                      if (self->queue_.front().stream) self->server_->count(self->id_, true);
                      self->queue_.pop_front();
                      self->write();
                    });
  }

  void closed() {
    if (closed_) return;
    closed_ = true;
    server_->sessions.erase(id_);
    if (server_->handlers.on_close) server_->handlers.on_close(id_);
  }

  Impl* server_;
  websocket::stream<beast::tcp_stream> ws_;
  ClientId id_;
  beast::flat_buffer buffer_;
  std::deque<Out> queue_;
  bool writing_ = false, closed_ = false;
};

void WsServer::Impl::accept() {
  acceptor.async_accept([self = this](beast::error_code ec, tcp::socket socket) {
    if (ec) return;  // the acceptor was closed
    // A small kernel send buffer: frames that cannot go wait in the client's queue, where newer
    // ones replace them, not several clouds deep in the socket (seconds of latency to a slow page).
    beast::error_code ignored;
    socket.set_option(asio::socket_base::send_buffer_size(kSocketSendBufferBytes), ignored);
    self->serve_http(std::make_shared<beast::tcp_stream>(std::move(socket)));
    self->accept();
  });
}

// One HTTP request: a WebSocket upgrade becomes a Session, anything else a file or an error.
void WsServer::Impl::serve_http(std::shared_ptr<beast::tcp_stream> stream) {
  auto buffer = std::make_shared<beast::flat_buffer>();
  auto req = std::make_shared<http::request<http::string_body>>();
  stream->expires_after(std::chrono::seconds(30));
  http::async_read(
      *stream, *buffer, *req,
      [self = this, stream, buffer, req](beast::error_code ec, std::size_t) {
        if (ec) return;
        if (websocket::is_upgrade(*req)) {
          const auto offered = std::string((*req)[http::field::sec_websocket_protocol]);
          stream->expires_never();
          auto s = std::make_shared<Session>(self, stream->release_socket(), self->next_client++);
          s->start(std::move(*req), offered.find(kSubprotocol) != std::string::npos);
          return;
        }
        auto res = self->respond(*req);
        http::async_write(*stream, *res, [stream, res](beast::error_code, std::size_t) {
          beast::error_code ignored;
          stream->socket().shutdown(tcp::socket::shutdown_send, ignored);
        });
      });
}

std::shared_ptr<WsServer::Impl::Response> WsServer::Impl::respond(
    const http::request<http::string_body>& req) {
  const auto text = [&](http::status status, std::string type, std::string body) {
    auto res = std::make_shared<Response>(status, req.version());
    res->set(http::field::server, "afford-viewer");
    res->set(http::field::content_type, type);
    res->body() = std::move(body);
    res->prepare_payload();
    return res;
  };
  if (req.method() != http::verb::get && req.method() != http::verb::head)
    return text(http::status::method_not_allowed, "text/plain", "GET only\n");
  const std::string target(req.target());
  const std::string path = target.substr(0, target.find('?'));
  if (const auto page = handlers.pages.find(path); page != handlers.pages.end())
    return text(http::status::ok, page->second.content_type, page->second.body);
  if (handlers.dynamic) {
    const auto q = target.find('?');
    try {
      if (auto page = handlers.dynamic(path, q == std::string::npos ? "" : target.substr(q + 1)))
        return text(http::status::ok, page->content_type, std::move(page->body));
    } catch (const std::invalid_argument& e) {
      return text(http::status::bad_request, "text/plain", std::string(e.what()) + "\n");
    }
  }
  if (const auto file = file_below(options.web_root, target)) {
    std::ifstream in(*file, std::ios::binary);
    std::ostringstream body;
    body << in.rdbuf();
    return text(http::status::ok, content_type(*file), body.str());
  }
  if ((path == "/" || path == "/channels") && handlers.index_html)
    return text(http::status::ok, "text/html; charset=utf-8", handlers.index_html());
  return text(http::status::not_found, "text/plain", fmt::format("{}: not found\n", target));
}

void WsServer::Impl::push(ClientId id, std::string bytes, bool binary,
                          std::optional<uint32_t> stream) {
  asio::post(ioc, [self = this, id, bytes = std::move(bytes), binary, stream]() mutable {
    const auto it = self->sessions.find(id);
    if (it == self->sessions.end()) return;
    if (const auto s = it->second.lock()) s->push(std::move(bytes), binary, stream);
  });
}

WsServer::WsServer(ServerOptions options, ServerHandlers handlers)
    : impl_(std::make_unique<Impl>()) {
  impl_->options = std::move(options);
  impl_->handlers = std::move(handlers);
  beast::error_code ec;
  const auto address = asio::ip::make_address(impl_->options.address, ec);
  if (ec)
    throw std::runtime_error(fmt::format("'{}' is not an IP address", impl_->options.address));
  const tcp::endpoint at{address, impl_->options.port};
  auto& a = impl_->acceptor;
  if (a.open(at.protocol(), ec); !ec) a.set_option(asio::socket_base::reuse_address(true), ec);
  if (!ec) a.bind(at, ec);
  if (!ec) a.listen(asio::socket_base::max_listen_connections, ec);
  if (ec)
    throw std::runtime_error(fmt::format("cannot listen on {}:{}: {}", impl_->options.address,
                                         impl_->options.port, ec.message()));
}

void WsServer::start() {
  impl_->accept();
  impl_->thread = std::thread([impl = impl_.get()] { impl->ioc.run(); });
}

WsServer::~WsServer() {
  asio::post(impl_->ioc, [impl = impl_.get()] {
    beast::error_code ignored;
    impl->acceptor.close(ignored);
    impl->ioc.stop();
  });
  if (impl_->thread.joinable()) impl_->thread.join();
  impl_->sessions.clear();  // the io_context's destruction then ends the sessions' pending work
}

uint16_t WsServer::port() const {
  return impl_->acceptor.local_endpoint().port();
}

void WsServer::send_text(ClientId client, std::string text) {
  impl_->push(client, std::move(text), false, std::nullopt);
}

void WsServer::send_data(ClientId client, uint32_t subscription, std::string frame) {
  impl_->push(client, std::move(frame), true, subscription);
}

std::map<ClientId, ClientCounters> WsServer::counters() const {
  std::lock_guard lock(impl_->counters_mutex);
  return impl_->counters;
}

}  // namespace afford::viewer
