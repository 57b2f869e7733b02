// `afford snapshot`: afford-viewer's page in headless Chromium (components/viewer/web/snapshot.mjs
// with puppeteer-core and Debian's chromium) written as a PNG, for figures and reports. The target
// is a running viewer's URL, or a scenario: then the scenario is started in the background
// (`afford scenario start --detach`, its viewer on a free port), the view is taken once the page
// has drawn what --need asks for, and the scenario is stopped again.
#include "snapshot_cmd.hpp"

#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <memory>
#include <stdexcept>

#include <fmt/format.h>

#include <afford/core/data_dir.hpp>
#include <afford/core/exit_codes.hpp>
#include <afford/core/files.hpp>
#include <afford/scenario/scenario.hpp>

#include "child.hpp"
#include "guarded.hpp"

namespace afford::cli {
namespace {

namespace fs = std::filesystem;

struct SnapshotArgs {
  std::string target, view = "overview", out, source, need, only, hide, size = "1280x800";
  double timeout_s = 180, settle_s = 1.5;
  bool at_end = false, panel = false;
};

// The page's named views (components/viewer/web/src/view3d.js).
const std::vector<std::string> kViews = {"overview", "front", "side", "top", "camera", "robot"};
// Extra time the browser gets beyond the page's wait: its start and the screenshot.
constexpr double kBrowserOverhead_s = 30;
// `scenario start --detach` and `scenario stop` (the latter waits for the components' grace).
constexpr double kScenarioStartWait_s = 60;
constexpr double kScenarioStopWait_s = 60;

// What ends a snapshot early, with its exit code: 69 when something it needs is not there (the
// browser's packages, a free port, the scenario's start), 1 when the browser failed.
class SnapshotError : public std::runtime_error {
 public:
  SnapshotError(int code, const std::string& what) : std::runtime_error(what), code(code) {}
  int code;
};
SnapshotError unavailable(const std::string& what) {
  return {kExitUnavailable, what};
}

// The viewer's npm folder, with puppeteer-core installed.
std::string web_dir() {
  const std::string web = data_file("components/viewer/web");
  std::error_code ec;
  if (!fs::exists(web + "/node_modules/puppeteer-core", ec) ||
      !fs::exists(web + "/snapshot.mjs", ec))
    throw unavailable(fmt::format(
        "{} has no puppeteer-core: run scripts/install-deps.sh in the source tree (npm ci)", web));
  return web;
}

// A TCP port nobody listens on now (the kernel's pick for port 0).
int free_port() {
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  if (fd < 0) throw unavailable("no socket for a free port");
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  socklen_t len = sizeof a;
  const bool ok = bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0 &&
                  getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len) == 0;
  close(fd);
  if (!ok) throw unavailable("cannot find a free port on 127.0.0.1");
  return ntohs(a.sin_port);
}

// The scenario's afford-viewer component (ScenarioError when it has none).
const scenario::Component& viewer_of(const scenario::Scenario& s) {
  for (const auto& c : s.components)
    if (fs::path(c.executable).filename() == "afford-viewer") return c;
  throw scenario::ScenarioError(fmt::format(
      "{}: no afford-viewer component to take the view from (docs/viewer.md: add one)", s.file));
}

int run_self(const std::vector<std::string>& args, double wait_s, const std::atomic<bool>& stop) {
  std::error_code ec;
  std::vector<std::string> argv{fs::read_symlink("/proc/self/exe", ec).string()};
  argv.insert(argv.end(), args.begin(), args.end());
  return Child(argv).wait(std::chrono::duration<double>(wait_s), stop);
}

// A scenario running in the background while it exists: started by the constructor (its viewer on
// `port`), stopped by the destructor.
class DetachedScenario {
 public:
  DetachedScenario(std::string file, const std::string& viewer, int port,
                   const std::atomic<bool>& stop)
      : file_(std::move(file)) {
    std::fprintf(stderr, "snapshot: starting %s (its viewer on port %d)\n", file_.c_str(), port);
    // --up-wait 0: the page itself waits for the viewer, and a scenario that ends by itself (its
    // planner) may be over before every component was up at once.
    const int rc = run_self({"scenario", "start", "--detach", file_, "--up-wait", "0", "--set",
                             fmt::format("{}.port={}", viewer, port)},
                            kScenarioStartWait_s, stop);
    started_ = true;
    if (rc != 0)
      throw unavailable(fmt::format("the scenario did not come up (afford scenario start: {})",
                                    rc < 0 ? std::string("stopped") : std::to_string(rc)));
  }
  ~DetachedScenario() {
    if (!started_) return;
    std::fprintf(stderr, "snapshot: stopping %s\n", file_.c_str());
    const std::atomic<bool> never{false};  // a Ctrl-C during the snapshot still stops it
    run_self({"scenario", "stop", file_}, kScenarioStopWait_s, never);
  }
  DetachedScenario(const DetachedScenario&) = delete;
  DetachedScenario& operator=(const DetachedScenario&) = delete;

 private:
  std::string file_;
  bool started_ = false;
};

// The page's view into `out` (written atomically: the browser fills a temporary file beside it).
int take(const SnapshotArgs& a, const std::string& url, const std::atomic<bool>& stop) {
  const std::string web = web_dir();
  int rc = -1;
  files::write_atomically(a.out, [&](const std::string& tmp) {
    std::vector<std::string> argv{"node",        web + "/snapshot.mjs",
                                  url,           a.view,
                                  tmp,           fmt::format("{}", a.timeout_s),
                                  "--size",      a.size,
                                  "--settle-ms", fmt::format("{}", a.settle_s * 1000)};
    if (!a.source.empty()) argv.insert(argv.end(), {"--source", a.source});
    if (!a.need.empty()) argv.insert(argv.end(), {"--need", a.need});
    if (!a.only.empty()) argv.insert(argv.end(), {"--only", a.only});
    if (!a.hide.empty()) argv.insert(argv.end(), {"--hide", a.hide});
    if (a.at_end) argv.push_back("--at-end");
    if (a.panel) argv.push_back("--panel");
    rc = Child(argv).wait(std::chrono::duration<double>(a.timeout_s + kBrowserOverhead_s), stop);
    if (rc != 0)
      throw SnapshotError(kExitFailure, rc < 0 ? "the browser was stopped (time out or Ctrl-C)"
                                               : fmt::format("the browser failed (exit {})", rc));
  });
  std::printf("wrote %s\n", a.out.c_str());
  return kExitOk;
}

int snapshot(const SnapshotArgs& a, const std::string& bin_dir, const std::atomic<bool>& stop) {
  if (a.target.rfind("http://", 0) == 0 || a.target.rfind("https://", 0) == 0)
    return take(a, a.target, stop);
  const auto s = scenario::Scenario::load(a.target, bin_dir);
  const auto& viewer = viewer_of(s);
  const int port = free_port();
  DetachedScenario running(a.target, viewer.name, port, stop);
  return take(a, fmt::format("http://127.0.0.1:{}/", port), stop);
}

}  // namespace

void add_snapshot_command(CLI::App& app, int& rc, const std::atomic<bool>& stop,
                          const std::string& bin_dir) {
  auto a = std::make_shared<SnapshotArgs>();
  auto* cmd = app.add_subcommand(
      "snapshot",
      "afford-viewer's 3D view as a PNG (headless Chromium): of a running viewer's URL, or of a "
      "scenario it starts and stops");
  cmd->add_option("target", a->target, "http://HOST:PORT/ of a viewer, or a scenario file")
      ->required();
  cmd->add_option(
         "--view", a->view,
         "overview, front, side, top (around what was perceived), camera (the robot's), or "
         "robot (the robot and its IK solutions)")
      ->check(CLI::IsMember(kViews));
  cmd->add_option("-o,--output", a->out, "PNG file")->required();
  cmd->add_option("--source", a->source,
                  "perception (one frame's primitives and hypotheses, the default) or memory "
                  "(what the robot believes, fused over its views)")
      ->check(CLI::IsMember({"perception", "memory"}));
  cmd->add_option("--need", a->need,
                  "wait until the page also has these: robot, ghosts (IK solutions), reachable, "
                  "verified (comma-separated)");
  cmd->add_option("--only", a->only,
                  "only these hypotheses: AFFORDANCE[:END_EFFECTOR],... (support:right_foot)");
  cmd->add_option("--hide", a->hide,
                  "layers not drawn: cloud, primitives, hypotheses, robot, ghosts, wrench "
                  "(comma-separated)");
  cmd->add_flag("--at-end", a->at_end,
                "once the page has what it needs, wait until the viewer goes away (a scenario "
                "that ends by itself) and take its last state");
  cmd->add_flag("--panel", a->panel,
                "the whole page with its side panel (components, statechart, verification "
                "results, hypotheses), not only the 3D view");
  cmd->add_option("--size", a->size, "image size WIDTHxHEIGHT in pixels")
      ->check(CLI::Validator(
          [](std::string& v) {
            unsigned w = 0, h = 0;
            return std::sscanf(v.c_str(), "%ux%u", &w, &h) == 2 && w >= 64 && h >= 64 &&
                           w <= 8192 && h <= 8192
                       ? std::string()
                       : std::string("must be WIDTHxHEIGHT, each 64 to 8192");
          },
          "WxH"));
  cmd->add_option("--timeout", a->timeout_s, "seconds the page may take to have what it needs")
      ->check(CLI::Range(1.0, 3600.0));
  cmd->add_option("--settle", a->settle_s, "seconds between framing the view and taking it")
      ->check(CLI::Range(0.0, 60.0));
  cmd->callback([a, &rc, &stop, bin_dir] {
    rc = guarded<scenario::ScenarioError>("afford snapshot", [&] {
      try {
        return snapshot(*a, bin_dir, stop);
      } catch (const SnapshotError& e) {
        std::fprintf(stderr, "afford snapshot: %s\n", e.what());
        return e.code;
      }
    });
  });
}

}  // namespace afford::cli
