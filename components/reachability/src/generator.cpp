#include <afford/reachability/generator.hpp>

#include <algorithm>
#include <cmath>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <thread>

#include <fmt/format.h>

#include <afford/core/random.hpp>
#include <afford/robot/collision.hpp>
#include <afford/robot/kinematics.hpp>
#include <afford/robot/leg_ik.hpp>
#include <afford/robot/manipulability.hpp>
#include <afford/robot/stability.hpp>
#include <afford/robot/stance.hpp>

namespace afford::reachability {

using namespace afford::robot;

namespace {

constexpr uint64_t kBatch = 256;  // samples a thread claims at a time (a few ms): the stop latency
// Beyond this the self-distance penalty is 1 - exp(-k d) > 0.999 (k = kSelfDistanceGainPerM):
// farther pairs are not computed.
constexpr double kSelfDistanceCutoffM = 0.23;

}  // namespace

struct Generator::Impl {
  Robot robot;
  SelfCollision collision;
  std::optional<LegIK> leg;  // double support: the right leg closed onto its stance pose
  bool foot_map = false;
  int eef_link = -1;
  Eigen::Isometry3d X_LE = Eigen::Isometry3d::Identity();
  Root root;  // the standing foot, at its stance pose
  Eigen::Isometry3d X_S_closed_foot = Eigen::Isometry3d::Identity();
  std::vector<int> free_joints;  // joints drawn at random (all but the closed leg's)
  SupportPolygon polygon;
  double stance_width = 0.2;
  QualityKind kind;
  Grid grid;
  std::vector<int> limb;        // the end effector's limb (manipulability's self-distance)
  std::vector<int> all_joints;  // 0 .. dof-1

  Impl(const Robot& r, const GenerationOptions& o)
      : robot(r), collision(robot.model, robot.description), kind(o.kind), grid(o.grid) {
    const auto& m = robot.model;
    const auto& d = robot.description;
    const auto& eef = d.end_effector(o.end_effector);
    eef_link = eef.link;
    X_LE = eef.X_LE;
    const auto& lf = d.end_effector(o.left_foot);
    const auto& rf = d.end_effector(o.right_foot);
    if (lf.kind != EndEffector::Kind::foot || rf.kind != EndEffector::Kind::foot) {
      throw std::invalid_argument(
          fmt::format("'{}' and '{}' must be feet", o.left_foot, o.right_foot));
    }
    const Stance stance = double_support_stance(robot, o.stance_width_m, o.left_foot, o.right_foot);
    stance_width = stance.width_m;
    const Eigen::Isometry3d X_SL = stance.X_S_left, X_SR = stance.X_S_right;
    foot_map = eef.kind == EndEffector::Kind::foot;
    const EndEffector& standing = foot_map && o.end_effector == o.left_foot ? rf : lf;
    const Eigen::Isometry3d X_S_standing = &standing == &rf ? X_SR : X_SL;
    root = Root{standing.link, X_S_standing * standing.X_LE.inverse()};
    std::vector<Eigen::Vector3d> contacts;
    for (const auto& c : standing.contacts_E) contacts.push_back(X_S_standing * c);
    std::vector<int> closed;
    if (!foot_map) {
      leg.emplace(m, d, o.right_foot, o.left_foot);
      X_S_closed_foot = X_SR;
      closed = leg->joints();
      for (const auto& c : rf.contacts_E) contacts.push_back(X_SR * c);
    }
    polygon = support_polygon(contacts);
    limb = limb_of(m, eef_link);
    for (int j = 0; j < m.dof(); ++j) all_joints.push_back(j);
    for (int j = 0; j < m.dof(); ++j) {
      if (std::find(closed.begin(), closed.end(), j) == closed.end()) free_joints.push_back(j);
    }
  }

  struct BatchCounts {
    uint64_t dropped = 0, unstable = 0, newly_filled = 0;
  };
  // Samples [b, e) into the map (cells raised to their quality), with the caller's scratch.
  BatchCounts draw_batch(uint64_t seed, uint64_t b, uint64_t e, ReachabilityMap& map,
                         RobotData& data, Sample& s) const {
    BatchCounts c;
    for (uint64_t i = b; i < e; ++i) {
      draw(seed, i, data, s);
      if (!s.valid) {
        ++c.dropped;
        continue;
      }
      if (s.quality <= 0) {
        ++c.unstable;
        continue;
      }
      if (s.cell < 0) continue;  // outside the map's bounds
      const uint8_t q = ReachabilityMap::quantize(s.quality);
      // Two threads may both see 0 here: the live count is an estimate, the final one is exact.
      if (std::atomic_ref<uint8_t>(map.cells()[static_cast<std::size_t>(s.cell)])
              .load(std::memory_order_relaxed) == 0)
        ++c.newly_filled;
      map.raise(static_cast<uint64_t>(s.cell), q);
    }
    return c;
  }

  // One sample into `out`, with the caller's scratch.
  void draw(uint64_t seed, uint64_t i, RobotData& data, Sample& out) const {
    const auto& m = robot.model;
    auto rng = afford::SplitMix64::for_item(seed, i);
    out.q = robot.description.rest_posture;
    for (int j : free_joints) {
      const auto& l = m.limits()[static_cast<std::size_t>(j)];
      const double lo = std::isfinite(l.lower) ? l.lower : -M_PI,
                   hi = std::isfinite(l.upper) ? l.upper : M_PI;
      out.q[j] = lo + (hi - lo) * rng.uniform();
    }
    out.valid = false;
    out.quality = 0;
    out.cell = -1;
    if (leg && !leg->solve(m, data, out.q, root, X_S_closed_foot, /*allow_numeric=*/false)) return;
    forward_kinematics(m, data, out.q, root);
    if (collision.in_collision(m, data)) return;
    out.valid = true;
    out.X_SE = frame_pose(m, data, eef_link) * X_LE;
    const double stability = stability_index(polygon, center_of_mass(m, data).head<2>());
    if (stability <= 0) return;  // not statically stable: stores nothing
    if (kind == QualityKind::manipulability) {
      Jacobian6 J;
      frame_jacobian(m, data, eef_link, J, X_LE.translation());
      // Ref. 19's self-distance: the end effector's limb to the rest of the body.
      const double d = collision.limb_distance(m, data, limb, kSelfDistanceCutoffM);
      out.quality =
          extended_manipulability(J, joint_limit_penalties(m.limits(), out.q, all_joints), d);
    } else {
      out.quality = stability;
    }
    if (out.quality > 0) out.cell = grid.index(out.X_SE);
  }
};

Generator::Generator(const Robot& robot, GenerationOptions options) : options_(std::move(options)) {
  if (options_.threads < 1 || options_.threads > 256)
    throw std::invalid_argument("threads must be in 1..256");
  if (options_.kind != QualityKind::stability && options_.kind != QualityKind::manipulability) {
    throw std::invalid_argument(
        "maps are generated for stability or manipulability; fuse them for the rest");
  }
  options_.grid.validate();
  impl_ = std::make_shared<const Impl>(robot, options_);
}

ReachabilityMap Generator::make_map() const {
  MapHeader h;
  h.robot_name = impl_->robot.model.name();
  h.urdf_hash = impl_->robot.model.urdf_hash();
  h.end_effector = options_.end_effector;
  h.stance_width_m = impl_->stance_width;
  h.kind = options_.kind;
  h.grid = options_.grid;
  h.seed = options_.seed;
  h.sample_offset = options_.first_sample;
  h.note = fmt::format("{} map of {} for {}, {} support", to_string(options_.kind),
                       options_.end_effector, h.robot_name, impl_->foot_map ? "single" : "double");
  return ReachabilityMap(h);
}

void check_map_robot(const MapHeader& h, const robot::RobotModel& m) {
  if (h.robot_name != m.name() || h.urdf_hash != m.urdf_hash()) {
    throw MapError(fmt::format("the map is for robot '{}' (URDF hash {:016x}), not '{}' ({:016x})",
                               h.robot_name, h.urdf_hash, m.name(), m.urdf_hash()));
  }
}

void Generator::check_resumable(const ReachabilityMap& map) const {
  const auto& h = map.header();
  check_map_robot(h, impl_->robot.model);
  if (h.end_effector != options_.end_effector || h.kind != options_.kind ||
      !(h.grid == options_.grid) || h.seed != options_.seed ||
      std::abs(h.stance_width_m - impl_->stance_width) > 1e-12) {
    throw MapError(
        "the map was made with another end effector, quality kind, grid, seed or stance");
  }
  const std::vector<SampleRange> drawn =
      h.samples == 0 ? std::vector<SampleRange>{}
                     : std::vector<SampleRange>{{h.sample_offset, h.sample_offset + h.samples}};
  if (h.sample_offset != options_.first_sample || h.ranges != drawn) {
    throw MapError(fmt::format(
        "the map holds samples from {} on ({} ranges), these options draw from {}: only a map "
        "generated by these options, not a merge, can be resumed",
        h.sample_offset, h.ranges.size(), options_.first_sample));
  }
}

Generator::Sample Generator::sample(uint64_t i) const {
  RobotData data(impl_->robot.model);
  Sample s;
  impl_->draw(options_.seed, i, data, s);
  return s;
}

namespace {

// Calls `report` every period on a thread of its own until destroyed (nothing when it is empty).
class PeriodicReport {
 public:
  PeriodicReport(std::function<void()> report, std::chrono::milliseconds period) {
    if (!report) return;
    thread_ = std::thread([this, report = std::move(report), period] {
      std::unique_lock lock(m_);
      while (!cv_.wait_for(lock, period, [&] { return finished_; })) report();
    });
  }
  ~PeriodicReport() {
    {
      std::lock_guard lock(m_);
      finished_ = true;
    }
    cv_.notify_all();
    if (thread_.joinable()) thread_.join();
  }
  PeriodicReport(const PeriodicReport&) = delete;
  PeriodicReport& operator=(const PeriodicReport&) = delete;

 private:
  std::mutex m_;
  std::condition_variable cv_;
  bool finished_ = false;
  std::thread thread_;
};

}  // namespace

Progress Generator::run(ReachabilityMap& map, const std::atomic<bool>* stop,
                        const std::function<void(const Progress&)>& on_progress,
                        std::chrono::milliseconds period) const {
  check_resumable(map);
  const uint64_t start = map.header().samples;
  const uint64_t target = std::max(options_.samples, start);
  // Sample indices are absolute: [first + start, first + target) of the seed.
  const uint64_t first = options_.first_sample;
  std::atomic<uint64_t> next{first + start}, done{0}, dropped{0}, unstable{0}, newly_filled{0};
  const uint64_t filled_before = map.filled();
  const auto t0 = std::chrono::steady_clock::now();
  const auto out_of_time = [&] {
    return options_.max_seconds > 0 &&
           std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() >=
               options_.max_seconds;
  };
  const auto worker = [&] {
    RobotData data(impl_->robot.model);
    Sample s;
    for (;;) {
      if ((stop && stop->load()) || out_of_time()) return;
      const uint64_t b = next.fetch_add(kBatch);
      if (b >= first + target) return;
      const uint64_t e = std::min(first + target, b + kBatch);
      const auto c = impl_->draw_batch(options_.seed, b, e, map, data, s);
      dropped += c.dropped;
      unstable += c.unstable;
      newly_filled += c.newly_filled;
      done += e - b;
    }
  };
  std::vector<std::thread> threads;
  for (int t = 0; t < options_.threads; ++t) threads.emplace_back(worker);
  const auto progress = [&](bool exact) {
    Progress p;
    p.samples = start + done.load();
    p.target = target;
    p.dropped = dropped.load();
    p.unstable = unstable.load();
    p.filled = exact ? map.filled() : filled_before + newly_filled.load();
    p.elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    p.samples_per_s = p.elapsed_s > 0 ? static_cast<double>(done.load()) / p.elapsed_s : 0;
    return p;
  };
  {
    const PeriodicReport reporter(on_progress
                                      ? std::function<void()>([&] { on_progress(progress(false)); })
                                      : std::function<void()>(),
                                  period);
    for (auto& t : threads) t.join();
  }
  // Every claimed batch was finished, so the samples drawn are exactly [start, start + done).
  map.header().samples = start + done.load();
  if (map.header().samples > 0) map.header().ranges = {{first, first + map.header().samples}};
  const Progress p = progress(true);
  if (on_progress) on_progress(p);
  return p;
}

GenerationOptions coarse_options(const std::string& end_effector, uint64_t samples, int threads) {
  GenerationOptions o;
  o.end_effector = end_effector;
  o.grid.min_m = {-0.6, -1.0, 0.0};
  o.grid.max_m = {1.2, 1.0, 2.0};
  o.grid.cell_m = 0.1;
  o.grid.dir_per_face = 3;
  o.grid.twist_bins = 6;
  o.samples = samples;
  o.threads = threads;
  return o;
}

GenerationOptions part_options(GenerationOptions o, uint64_t k, uint64_t n) {
  if (n == 0 || k >= n)
    throw std::invalid_argument(fmt::format("part {} of {}: parts are numbered 1 to N", k + 1, n));
  // Boundaries at floor(k T / n): the parts tile [0, T) whatever T and n are.
  const auto boundary = [&](uint64_t i) {
    return static_cast<uint64_t>(static_cast<unsigned __int128>(o.samples) * i / n);
  };
  o.first_sample = boundary(k);
  o.samples = boundary(k + 1) - boundary(k);
  return o;
}

std::vector<std::string> generate_maps(const robot::Robot& robot,
                                       const std::vector<GenerationOptions>& options,
                                       const std::string& prefix) {
  std::vector<std::string> files;
  for (const auto& o : options) {
    const Generator gen(robot, o);
    auto map = gen.make_map();
    gen.run(map);
    files.push_back(prefix + o.end_effector + ".afrm");
    map.save(files.back());
  }
  return files;
}

}  // namespace afford::reachability
