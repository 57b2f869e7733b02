#include <afford/hal/can/socket.hpp>

#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <thread>
#include <utility>

#include <fmt/format.h>

namespace afford::hal::can {
namespace {

std::string errno_text(int e) {
  return fmt::format("{} ({})", std::strerror(e), e);
}

timespec to_timespec(std::chrono::nanoseconds t) {
  if (t < std::chrono::nanoseconds::zero()) t = std::chrono::nanoseconds::zero();
  return timespec{static_cast<time_t>(t.count() / 1'000'000'000),
                  static_cast<long>(t.count() % 1'000'000'000)};
}

bool is_down_errno(int e) {
  return e == ENETDOWN || e == ENODEV || e == ENXIO || e == ENETUNREACH;
}

}  // namespace

bool Socket::kernel_supports_can() {
  const int fd = ::socket(PF_CAN, SOCK_RAW | SOCK_CLOEXEC, CAN_RAW);
  if (fd < 0) return false;
  ::close(fd);
  return true;
}

Socket::Socket(const std::string& interface, const SocketOptions& options)
    : interface_(interface), options_(options) {
  if (interface.empty() || interface.size() >= IFNAMSIZ)
    throw CanError(fmt::format("CAN interface name '{}' is empty or longer than {} characters",
                               interface, IFNAMSIZ - 1));
  fd_ = ::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
  if (fd_ < 0) {
    const int e = errno;
    if (e == EAFNOSUPPORT || e == EPROTONOSUPPORT)
      throw CanError(fmt::format(
          "this kernel has no SocketCAN (socket(PF_CAN): {}); load the can and can_raw modules, "
          "or run inside the project's vcan VM (tools/vcan-vm, docs/testing.md)",
          errno_text(e)));
    throw CanError(fmt::format("socket(PF_CAN, CAN_RAW): {}", errno_text(e)));
  }
  try {
    const unsigned index = ::if_nametoindex(interface.c_str());
    if (index == 0)
      throw CanError(fmt::format("CAN interface '{}' not found: {} (is it up? `ip link show {}`)",
                                 interface, errno_text(errno), interface));
    auto opt = [&](int level, int name, const void* v, socklen_t n, const char* what) {
      if (::setsockopt(fd_, level, name, v, n) != 0)
        throw CanError(
            fmt::format("CAN interface '{}': setting {}: {}", interface, what, errno_text(errno)));
    };
    const int on = 1;
    opt(SOL_SOCKET, SO_TIMESTAMPNS, &on, sizeof on, "SO_TIMESTAMPNS");
    opt(SOL_SOCKET, SO_RXQ_OVFL, &on, sizeof on, "SO_RXQ_OVFL");
    if (options.receive_buffer_bytes > 0)
      opt(SOL_SOCKET, SO_RCVBUF, &options.receive_buffer_bytes, sizeof(int), "SO_RCVBUF");
    const can_err_mask_t err_mask = options.error_frames ? CAN_ERR_MASK : 0;
    opt(SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &err_mask, sizeof err_mask, "CAN_RAW_ERR_FILTER");
    const int own = options.receive_own ? 1 : 0;
    opt(SOL_CAN_RAW, CAN_RAW_RECV_OWN_MSGS, &own, sizeof own, "CAN_RAW_RECV_OWN_MSGS");
    set_filters(options.filters);
    sockaddr_can addr{};
    addr.can_family = AF_CAN;
    addr.can_ifindex = static_cast<int>(index);
    if (::bind(fd_, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0)
      throw CanError(
          fmt::format("binding to CAN interface '{}': {}", interface, errno_text(errno)));
  } catch (...) {
    close_fd();
    throw;
  }
}

Socket::~Socket() {
  close_fd();
}

Socket::Socket(Socket&& o) noexcept
    : fd_(std::exchange(o.fd_, -1)),
      interface_(std::move(o.interface_)),
      options_(std::move(o.options_)),
      stats_(o.stats_),
      last_error_(std::move(o.last_error_)),
      last_drop_count_(o.last_drop_count_),
      pending_(std::move(o.pending_)) {}

Socket& Socket::operator=(Socket&& o) noexcept {
  if (this != &o) {
    close_fd();
    fd_ = std::exchange(o.fd_, -1);
    interface_ = std::move(o.interface_);
    options_ = std::move(o.options_);
    pending_ = std::move(o.pending_);
    stats_ = o.stats_;
    last_error_ = std::move(o.last_error_);
    last_drop_count_ = o.last_drop_count_;
  }
  return *this;
}

void Socket::close_fd() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

void Socket::set_filters(const std::vector<Filter>& filters) {
  std::vector<can_filter> f;
  for (const auto& x : filters) {
    can_filter k{};
    k.can_id = x.extended ? (x.id | CAN_EFF_FLAG) : x.id;
    // Matching the EFF flag keeps standard filters from passing extended frames.
    k.can_mask =
        (x.mask & (x.extended ? CAN_EFF_MASK : CAN_SFF_MASK)) | CAN_EFF_FLAG | CAN_RTR_FLAG;
    f.push_back(k);
  }
  // No filter: pass everything (an empty filter list would pass nothing).
  if (f.empty()) f.push_back(can_filter{0, 0});
  if (::setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_FILTER, f.data(),
                   static_cast<socklen_t>(f.size() * sizeof(can_filter))) != 0)
    throw CanError(fmt::format("CAN interface '{}': setting receive filters: {}", interface_,
                               errno_text(errno)));
}

SendStatus Socket::send(const Frame& f) {
  check(f);
  can_frame raw{};
  raw.can_id = f.id | (f.extended ? CAN_EFF_FLAG : 0u) | (f.rtr ? CAN_RTR_FLAG : 0u);
  raw.can_dlc = f.dlc;
  std::memcpy(raw.data, f.data.data(), f.dlc);
  const auto deadline = std::chrono::steady_clock::now() + options_.send_timeout;
  for (;;) {
    const ssize_t n = ::write(fd_, &raw, sizeof raw);
    if (n == static_cast<ssize_t>(sizeof raw)) {
      ++stats_.sent;
      return SendStatus::ok;
    }
    const int e = n < 0 ? errno : EIO;
    if (e == EINTR) continue;
    if (e == ENOBUFS || e == EAGAIN) {
      // The device queue is full. POLLOUT is not reliable for CAN (ENOBUFS comes from the
      // qdisc, not the socket buffer), so wait a little and try again until the deadline.
      const auto now = std::chrono::steady_clock::now();
      if (now >= deadline) {
        ++stats_.send_failures;
        last_error_ = "transmit queue full: " + errno_text(e);
        return SendStatus::queue_full;
      }
      ++stats_.send_retries;
      pollfd p{fd_, POLLOUT, 0};
      ::poll(&p, 1, 0);
      std::this_thread::sleep_for(
          std::min<std::chrono::nanoseconds>(std::chrono::microseconds(50), deadline - now));
      continue;
    }
    ++stats_.send_failures;
    last_error_ = errno_text(e);
    return is_down_errno(e) ? SendStatus::bus_down : SendStatus::error;
  }
}

std::optional<Event> Socket::receive(std::chrono::nanoseconds timeout) {
  if (!pending_.empty()) {
    const auto e = pending_.front();
    pending_.pop_front();
    return e;
  }
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    can_frame raw{};
    iovec iov{&raw, sizeof raw};
    alignas(cmsghdr) char control[CMSG_SPACE(sizeof(timespec)) + CMSG_SPACE(sizeof(uint32_t))];
    msghdr msg{};
    msg.msg_iov = &iov;
    msg.msg_iovlen = 1;
    msg.msg_control = control;
    msg.msg_controllen = sizeof control;
    const ssize_t n = ::recvmsg(fd_, &msg, MSG_DONTWAIT);
    if (n < 0) {
      const int e = errno;
      if (e == EINTR) continue;
      if (e != EAGAIN && e != EWOULDBLOCK) {
        last_error_ = errno_text(e);
        // A vanished interface: report as a bus event so the caller can reconnect.
        if (is_down_errno(e)) return ErrorEvent{ErrorKind::interface_down, 0, 0, 0};
        return std::nullopt;
      }
      const auto now = std::chrono::steady_clock::now();
      if (now >= deadline) return std::nullopt;
      // ppoll: microsecond timeouts (poll's milliseconds would overshoot a 1 kHz loop's deadline).
      pollfd p{fd_, POLLIN, 0};
      const timespec ts = to_timespec(deadline - now);
      const int r = ::ppoll(&p, 1, &ts, nullptr);
      if (r == 0) return std::nullopt;
      if (r > 0 && (p.revents & (POLLERR | POLLHUP | POLLNVAL)) && !(p.revents & POLLIN)) {
        last_error_ = "socket error (POLLERR)";
        return std::nullopt;
      }
      continue;
    }
    if (n != static_cast<ssize_t>(sizeof raw)) continue;  // CAN FD frames are not ours: skip
    int64_t stamp_ns = 0;
    for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c != nullptr; c = CMSG_NXTHDR(&msg, c)) {
      if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SCM_TIMESTAMPNS) {
        timespec ts{};
        std::memcpy(&ts, CMSG_DATA(c), sizeof ts);
        stamp_ns = static_cast<int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
      } else if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SO_RXQ_OVFL) {
        uint32_t drops = 0;
        std::memcpy(&drops, CMSG_DATA(c), sizeof drops);
        stats_.kernel_drops += drops - last_drop_count_;  // the kernel's count is cumulative
        last_drop_count_ = drops;
      }
    }
    std::array<uint8_t, 8> data{};
    std::memcpy(data.data(), raw.data, 8);
    if (raw.can_id & CAN_ERR_FLAG) {
      ++stats_.error_frames;
      auto events = decode_error_frame(raw.can_id & CAN_ERR_MASK, data, stamp_ns);
      if (events.empty()) continue;
      pending_.assign(events.begin() + 1, events.end());
      return events.front();
    }
    ++stats_.received;
    Frame f;
    f.extended = (raw.can_id & CAN_EFF_FLAG) != 0;
    f.rtr = (raw.can_id & CAN_RTR_FLAG) != 0;
    f.id = raw.can_id & (f.extended ? CAN_EFF_MASK : CAN_SFF_MASK);
    f.dlc = std::min<uint8_t>(raw.can_dlc, kMaxDlc);
    f.data = data;
    f.stamp_ns = stamp_ns;
    return f;
  }
}

}  // namespace afford::hal::can
