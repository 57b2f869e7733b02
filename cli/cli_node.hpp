#pragma once
// The DDS side every `afford` subcommand shares: its node, and a bounded wait that Ctrl-C ends.
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>

#include <afford/core/node.hpp>

namespace afford::cli {

/// The tool's node options: name "afford-cli", the --domain given (< 0: AFFORD_DOMAIN, else 0).
inline Node::Options cli_node_options(int domain) {
  Node::Options o;
  o.name = "afford-cli";
  if (domain >= 0) o.domain_id = domain;
  return o;
}

/// Waits on cv (lock held) until pred() holds, stop is set (Ctrl-C) or wait_s have passed; returns
/// pred().
template <class Pred>
bool wait_until(std::condition_variable& cv, std::unique_lock<std::mutex>& lock, double wait_s,
                const std::atomic<bool>& stop, Pred pred) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(wait_s);
  while (!pred() && !stop && std::chrono::steady_clock::now() < deadline)
    cv.wait_for(lock, std::chrono::milliseconds(100));
  return pred();
}

}  // namespace afford::cli
