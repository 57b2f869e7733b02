// afford reachability generate|merge|fuse|info|query
#include "reachability_cmd.hpp"

#include "guarded.hpp"
#include "validators.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <afford/core/exit_codes.hpp>
#include <afford/reachability/generator.hpp>
#include <afford/reachability/query.hpp>
#include <afford/reachability/slice.hpp>
#include <afford/robot/stance.hpp>

namespace afford::cli {
namespace {

using namespace afford::reachability;

struct GenerateArgs {
  std::string robot, out, eef = "right_hand", kind = "stability", fill_log, part;
  uint64_t seed = 1, samples = 10'000'000;
  int threads = 1;
  double minutes = 0, cell_m = 0.05, stance_width_m = 0;
  int dir_per_face = 5, twist_bins = 18;
  std::vector<double> min_m{-1.2, -1.3, 0.0}, max_m{1.3, 1.3, 2.2};  // GridSpec's defaults
  bool resume = false, quiet = false, coarse = false;
};

std::string human(double v) {
  if (v >= 1e9) return fmt::format("{:.2f}G", v / 1e9);
  if (v >= 1e6) return fmt::format("{:.2f}M", v / 1e6);
  if (v >= 1e3) return fmt::format("{:.1f}k", v / 1e3);
  return fmt::format("{:.0f}", v);
}

std::string duration(double s) {
  if (!std::isfinite(s) || s < 0) return "?";
  const auto t = static_cast<long long>(s);
  return t >= 3600 ? fmt::format("{}h{:02}m", t / 3600, t / 60 % 60)
                   : fmt::format("{}m{:02}s", t / 60, t % 60);
}

nlohmann::json ranges_json(const std::vector<SampleRange>& ranges) {
  auto j = nlohmann::json::array();
  for (const auto& r : ranges) j.push_back({r.first, r.end});
  return j;
}

// " (indices [0, 5000) [10000, 15000))": where a part or a merge of parts lies in its seed.
std::string ranges_text(const std::vector<SampleRange>& ranges) {
  if (ranges.empty()) return "";
  std::string s = " (indices";
  for (const auto& r : ranges) s += fmt::format(" [{}, {})", r.first, r.end);
  return s + ")";
}

GenerationOptions generation_options(const GenerateArgs& a) {
  GenerationOptions o;
  o.end_effector = a.eef;
  o.kind = quality_kind_from_string(a.kind);
  o.seed = a.seed;
  o.threads = a.threads;
  o.samples = a.samples;
  if (!a.part.empty()) {
    unsigned long long k = 0, n = 0;
    char rest = 0;
    if (std::sscanf(a.part.c_str(), "%llu/%llu%c", &k, &n, &rest) != 2 || k < 1 || k > n)
      throw std::invalid_argument(
          fmt::format("--part '{}': expected K/N with 1 <= K <= N", a.part));
    o = part_options(o, k - 1, n);
  }
  o.max_seconds = a.minutes * 60;
  o.stance_width_m = a.stance_width_m;
  if (a.min_m.size() != 3 || a.max_m.size() != 3)
    throw std::invalid_argument("--min and --max take x,y,z");
  o.grid.min_m = Eigen::Vector3d(a.min_m[0], a.min_m[1], a.min_m[2]);
  o.grid.max_m = Eigen::Vector3d(a.max_m[0], a.max_m[1], a.max_m[2]);
  o.grid.cell_m = a.cell_m;
  o.grid.dir_per_face = a.dir_per_face;
  o.grid.twist_bins = a.twist_bins;
  return o;
}

// The map in --out to resume, or a new one (an existing file without --resume is an error).
ReachabilityMap open_map(const Generator& gen, const GenerateArgs& a) {
  if (a.resume && std::filesystem::exists(a.out)) {
    auto m = ReachabilityMap::load(a.out);
    gen.check_resumable(m);
    std::fprintf(stderr, "resuming %s at sample %llu\n", a.out.c_str(),
                 static_cast<unsigned long long>(m.header().samples));
    return m;
  }
  if (std::filesystem::exists(a.out))
    throw MapError(fmt::format("{} exists: give --resume to continue it, or another --out", a.out));
  return gen.make_map();
}

// The --fill-log CSV (Fig. 5): a resumed run appends and continues the log's clock.
struct FillLog {
  std::ofstream out;
  double offset_s = 0;
  FillLog(const std::string& path, bool resume) {
    if (path.empty()) return;
    const bool exists = resume && std::filesystem::exists(path);
    if (exists) {
      std::ifstream old(path);
      std::string line, last;
      while (std::getline(old, line)) {
        if (!line.empty()) last = line;
      }
      offset_s = std::atof(last.c_str());
    }
    out.open(path, exists ? std::ios::app : std::ios::trunc);
    if (!out) throw std::runtime_error("cannot write " + path);
    if (!exists) out << "elapsed_s,samples,filled,samples_per_s\n";
  }
  void add(const Progress& p) {
    if (out)
      out << fmt::format("{:.2f},{},{},{:.0f}\n", offset_s + p.elapsed_s, p.samples, p.filled,
                         p.samples_per_s)
          << std::flush;
  }
};

// The progress bar (a line per report when stderr is no terminal).
void print_progress(const Progress& p, double max_seconds, bool tty) {
  double frac = p.target > 0 ? static_cast<double>(p.samples) / static_cast<double>(p.target) : 0;
  const double eta_s =
      p.samples_per_s > 0 ? static_cast<double>(p.target - p.samples) / p.samples_per_s : NAN;
  const double time_left = max_seconds > 0 ? std::min(eta_s, max_seconds - p.elapsed_s) : eta_s;
  const bool timed = p.target >= GenerationOptions::kUnlimited && max_seconds > 0;
  if (timed) frac = std::clamp(p.elapsed_s / max_seconds, 0.0, 1.0);  // only time ends it
  const int width = 30, bar = static_cast<int>(frac * width);
  std::fprintf(stderr, "%s[%s%s] %5.1f%%  %s samples  %s/s  %s cells filled  ETA %s   %s",
               tty ? "\r" : "", std::string(static_cast<std::size_t>(bar), '#').c_str(),
               std::string(static_cast<std::size_t>(width - bar), ' ').c_str(), 100 * frac,
               human(static_cast<double>(p.samples)).c_str(), human(p.samples_per_s).c_str(),
               human(static_cast<double>(p.filled)).c_str(), duration(time_left).c_str(),
               tty ? "" : "\n");
}

int generate(const GenerateArgs& a, const std::atomic<bool>& stop) {
  const auto robot = robot::Robot::load(a.robot);
  const GenerationOptions o = generation_options(a);
  const Generator gen(robot, o);
  ReachabilityMap map = open_map(gen, a);
  const Grid& g = map.grid();
  const auto dims = g.position_dims();
  std::fprintf(
      stderr,
      "%s: %d x %d x %d positions (%.3f m) x %d orientations = %s cells (%.0f MB), %d thread(s)\n",
      map.header().note.c_str(), dims[0], dims[1], dims[2], o.grid.cell_m, g.orientation_cells(),
      human(static_cast<double>(g.size())).c_str(), static_cast<double>(g.size()) / 1e6, o.threads);
  FillLog log(a.fill_log, a.resume);
  const bool tty = ::isatty(STDERR_FILENO) != 0;
  const Progress p = gen.run(map, &stop, [&](const Progress& x) {
    log.add(x);
    if (!a.quiet) print_progress(x, o.max_seconds, tty);
  });
  if (tty && !a.quiet) std::fprintf(stderr, "\n");
  map.save(a.out);
  const std::string ended =
      stop.load() ? "stopped (signal)"
      : p.samples >= p.target
          ? fmt::format("ended: --samples {} drawn", human(static_cast<double>(p.target)))
          : fmt::format("ended: --minutes {:g} passed", a.minutes);
  std::fprintf(
      stderr,
      "saved %s: %llu samples (%llu dropped: leg not closable or self-colliding; %llu unstable), "
      "%llu cells filled (%.2f%%), %.1f s; %s\n",
      a.out.c_str(), static_cast<unsigned long long>(p.samples),
      static_cast<unsigned long long>(p.dropped), static_cast<unsigned long long>(p.unstable),
      static_cast<unsigned long long>(p.filled),
      100.0 * static_cast<double>(p.filled) / static_cast<double>(g.size()), p.elapsed_s,
      ended.c_str());
  return kExitOk;
}

int info(const std::string& path, bool json) {
  const auto m = ReachabilityMap::load(path);
  const auto& h = m.header();
  const auto dims = m.grid().position_dims();
  const uint64_t filled = m.filled();
  const auto hist = m.histogram(10);
  if (json) {
    nlohmann::ordered_json j{{"robot", h.robot_name},
                             {"urdf_hash", fmt::format("{:016x}", h.urdf_hash)},
                             {"end_effector", h.end_effector},
                             {"frame", h.frame},
                             {"kind", to_string(h.kind)},
                             {"stance_width_m", h.stance_width_m},
                             {"min_m", {h.grid.min_m.x(), h.grid.min_m.y(), h.grid.min_m.z()}},
                             {"max_m", {h.grid.max_m.x(), h.grid.max_m.y(), h.grid.max_m.z()}},
                             {"cell_m", h.grid.cell_m},
                             {"dir_per_face", h.grid.dir_per_face},
                             {"twist_bins", h.grid.twist_bins},
                             {"cells", m.grid().size()},
                             {"filled", filled},
                             {"samples", h.samples},
                             {"seed", h.seed},
                             {"sample_ranges", ranges_json(h.ranges)},
                             {"histogram", hist},
                             {"note", h.note}};
    std::cout << j.dump(2) << "\n";
    return kExitOk;
  }
  std::cout << fmt::format("{}: {} map of '{}' for robot {} (URDF {:016x})\n", path,
                           to_string(h.kind), h.end_effector, h.robot_name, h.urdf_hash);
  std::cout << fmt::format("  frame {} (soles {:.3f} m apart), seed {}, {} samples{}\n", h.frame,
                           h.stance_width_m, h.seed, h.samples, ranges_text(h.ranges));
  std::cout << fmt::format(
      "  grid: x [{}, {}] y [{}, {}] z [{}, {}] m, cells of {} m: {} x {} x {} positions;\n"
      "        {} directions ({} per cube face edge) x {} twists = {} orientations; {} cells\n",
      h.grid.min_m.x(), h.grid.max_m.x(), h.grid.min_m.y(), h.grid.max_m.y(), h.grid.min_m.z(),
      h.grid.max_m.z(), h.grid.cell_m, dims[0], dims[1], dims[2],
      6 * h.grid.dir_per_face * h.grid.dir_per_face, h.grid.dir_per_face, h.grid.twist_bins,
      m.grid().orientation_cells(), m.grid().size());
  // The box of positions with any filled cell: what the grid's bounds must cover.
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e9), hi = Eigen::Vector3d::Constant(-1e9);
  const int n_orient = m.grid().orientation_cells();
  for (uint64_t p = 0; p < m.grid().size() / static_cast<uint64_t>(n_orient); ++p) {
    const uint8_t* c = m.cells().data() + p * static_cast<uint64_t>(n_orient);
    if (std::any_of(c, c + n_orient, [](uint8_t v) { return v != 0; })) {
      const Eigen::Vector3d x = m.grid().position_center(static_cast<int64_t>(p));
      lo = lo.cwiseMin(x);
      hi = hi.cwiseMax(x);
    }
  }
  if (filled > 0) {
    std::cout << fmt::format(
        "  filled positions span x [{:.3f}, {:.3f}] y [{:.3f}, {:.3f}] z [{:.3f}, {:.3f}] m (cell "
        "centres)\n",
        lo.x(), hi.x(), lo.y(), hi.y(), lo.z(), hi.z());
  }
  std::cout << fmt::format(
      "  filled: {} cells ({:.3f}%)\n  quality histogram (0-0.1 ... 0.9-1):", filled,
      100.0 * static_cast<double>(filled) / static_cast<double>(m.grid().size()));
  for (auto c : hist) std::cout << " " << c;
  std::cout << "\n";
  return kExitOk;
}

std::vector<double> parse_list(const std::string& s, std::size_t n, const std::string& what) {
  std::vector<double> v;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) {
    char* end = nullptr;
    const double x = std::strtod(item.c_str(), &end);
    if (item.empty() || *end != '\0' || !std::isfinite(x))
      throw std::invalid_argument(fmt::format("{}: '{}' is not a number", what, item));
    v.push_back(x);
  }
  if (v.size() != n)
    throw std::invalid_argument(fmt::format("{}: expected {} comma-separated numbers", what, n));
  return v;
}

// Omega of Eq. 5 from the command line: --axis x|y|z and --direction x,y,z.
OrientationSet orientation_set(const Grid& grid, const std::string& axis,
                               const std::string& direction) {
  const auto d = parse_list(direction, 3, "--direction x,y,z");
  const int a = axis == "x" ? 0 : axis == "y" ? 1 : axis == "z" ? 2 : -1;
  if (a < 0) throw std::invalid_argument("--axis must be x, y or z");
  return OrientationSet(grid, AxisAlignment{a, Eigen::Vector3d(d[0], d[1], d[2])});
}

struct QueryArgs {
  std::string map, pose, point, axis = "z", direction = "0,0,1";
  bool json = false;
};

int query(const QueryArgs& a) {
  const auto m = ReachabilityMap::load(a.map);
  nlohmann::ordered_json j;
  if (!a.pose.empty()) {
    const auto v = parse_list(a.pose, 7, "--pose x,y,z,qx,qy,qz,qw");
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.translation() = Eigen::Vector3d(v[0], v[1], v[2]);
    X.linear() = Eigen::Quaterniond(v[6], v[3], v[4], v[5]).normalized().toRotationMatrix();
    j["quality"] = m.quality(X);
  } else {
    const auto p = parse_list(a.point, 3, "--point x,y,z");
    const OrientationSet set = orientation_set(m.grid(), a.axis, a.direction);
    int best = -1;
    j["quality"] = best_quality(m, Eigen::Vector3d(p[0], p[1], p[2]), set, &best);
    j["orientations_searched"] = set.cells().size();
    if (best >= 0) {
      const Eigen::Quaterniond q(set.rotations()[static_cast<std::size_t>(best)]);
      j["best_orientation_xyzw"] = {q.x(), q.y(), q.z(), q.w()};
    }
  }
  if (a.json) {
    std::cout << j.dump() << "\n";
  } else {
    const double q = j["quality"].get<double>();
    std::cout << fmt::format("quality {:.4f}{}\n", q,
                             q > 0 ? ""
                                   : fmt::format(" (cell never reached: none of the map's {} "
                                                 "samples gave it a quality above 0)",
                                                 m.header().samples));
  }
  return kExitOk;
}

struct SliceArgs {
  std::string map, out, normal = "z", axis, direction = "0,0,1", robot;
  double value = 1.0;
  int scale = 8;
  bool normalize = false, plain = false;
};

// The soles the map's samples stood on, seen along `normal`: both, or for a foot's map the other.
std::vector<std::vector<std::pair<double, double>>> soles_of(const std::string& robot_file,
                                                             const MapHeader& h, char normal) {
  const auto robot = robot::Robot::load(robot_file);
  try {
    check_map_robot(h, robot.model);
  } catch (const MapError& e) {
    throw MapError(fmt::format("--robot {}: {}", robot_file, e.what()));
  }
  const auto stance = robot::double_support_stance(robot, h.stance_width_m);
  std::vector<std::vector<Eigen::Vector3d>> soles;
  if (h.end_effector != "left_foot") soles.push_back(stance.left_contacts_S);
  if (h.end_effector != "right_foot") soles.push_back(stance.right_contacts_S);
  return footprint_uv(soles, normal);
}

int slice(const SliceArgs& a) {
  const auto m = ReachabilityMap::load(a.map);
  std::optional<OrientationSet> set;
  if (!a.axis.empty()) set.emplace(orientation_set(m.grid(), a.axis, a.direction));
  if (a.normal.size() != 1) throw std::invalid_argument("--normal must be x, y or z");
  auto img = render_slice(m, a.normal[0], a.value, set ? &*set : nullptr, a.scale);
  if (a.normalize) normalize(img);
  const std::string title =
      fmt::format("{}: {} = {:.2f} m, {}{}", m.header().note, a.normal, a.value,
                  a.axis.empty() ? "best of all orientations"
                                 : fmt::format("TCP {} along ({})", a.axis, a.direction),
                  a.normalize ? ", scaled to [0, 1]" : "");
  auto annotation = annotation_of(m, a.normal[0], a.value, title);
  if (!a.robot.empty()) annotation.footprint_uv_m = soles_of(a.robot, m.header(), a.normal[0]);
  const auto figure = a.plain ? img : annotated(img, annotation);
  write_png(a.out, figure);
  const auto reached =
      std::count_if(img.quality.begin(), img.quality.end(), [](double q) { return q > 0; });
  std::fprintf(stderr, "wrote %s: %d x %d px, %d x %d cells at %s = %.3f m, %ld reached\n",
               a.out.c_str(), figure.width, figure.height, img.cells_u, img.cells_v,
               a.normal.c_str(), a.value, static_cast<long>(reached));
  return kExitOk;
}

int guarded(const std::function<int()>& f) {
  return cli::guarded<MapError, robot::ModelError>("afford reachability", f);
}

}  // namespace

namespace {

void add_generate(CLI::App* r, int& rc, const std::atomic<bool>& stop) {
  auto g = std::make_shared<GenerateArgs>();
  auto* gen =
      r->add_subcommand("generate", "sample whole-body configurations into a map (Ctrl-C saves)");
  gen->add_option("--robot", g->robot, "robot description YAML (with its urdf)")
      ->required()
      ->check(CLI::ExistingFile);
  gen->add_option("-o,--out", g->out, "map file to write")->required();
  gen->add_option("--eef", g->eef, "end effector")->capture_default_str();
  gen->add_option("--kind", g->kind, "stability or manipulability")->capture_default_str();
  gen->add_option("--seed", g->seed, "random seed")->check(kCount)->capture_default_str();
  gen->add_option("--samples", g->samples,
                  "total samples the map should have (default 10 M; with --minutes alone: no "
                  "limit, time ends the run)")
      ->check(kCount)
      ->capture_default_str();
  gen->add_option("--part", g->part,
                  "K/N: draw the K-th of N disjoint parts of the --samples (one per process or "
                  "PC; `merge` joins them into the map one process makes)");
  gen->add_option("--minutes", g->minutes,
                  "stop after this many minutes (0: no limit); without --samples, time alone ends "
                  "the run")
      ->check(finite_range(0, 1e6, "minutes"));
  gen->add_option("-j,--threads", g->threads, "threads")->capture_default_str();
  gen->add_option("--cell", g->cell_m, "position cell edge (m)")->capture_default_str();
  gen->add_option("--dir-per-face", g->dir_per_face, "orientation: cube-map cells per face edge")
      ->capture_default_str();
  gen->add_option("--twist-bins", g->twist_bins, "orientation: twist bins")->capture_default_str();
  gen->add_option("--min", g->min_m, "lower position bounds x y z (m)")->expected(3);
  gen->add_option("--max", g->max_m, "upper position bounds x y z (m)")->expected(3);
  gen->add_option("--stance-width", g->stance_width_m,
                  "distance between the soles (m; 0: as at rest)")
      ->check(finite_range(0, 2, "a distance in m"));
  gen->add_option("--fill-log", g->fill_log,
                  "CSV of fill level over time (elapsed_s,samples,filled)");
  gen->add_flag("--coarse", g->coarse,
                "the coarse grid and sample count of demos and tests (10 cm, 324 orientations, "
                "1.5 M samples; options given beside it win)");
  gen->add_flag("--resume", g->resume, "continue the map in --out");
  gen->add_flag("-q,--quiet", g->quiet, "no progress bar");
  gen->callback([g, gen, &rc, &stop] {
    if (g->coarse) {
      // reachability::coarse_options, one definition for the library's tests and the scenarios.
      const GenerationOptions c = coarse_options(g->eef);
      const auto unset = [gen](const char* option) { return gen->count(option) == 0; };
      if (unset("--samples")) g->samples = c.samples;
      if (unset("--cell")) g->cell_m = c.grid.cell_m;
      if (unset("--dir-per-face")) g->dir_per_face = c.grid.dir_per_face;
      if (unset("--twist-bins")) g->twist_bins = c.grid.twist_bins;
      if (unset("--min")) g->min_m = {c.grid.min_m.x(), c.grid.min_m.y(), c.grid.min_m.z()};
      if (unset("--max")) g->max_m = {c.grid.max_m.x(), c.grid.max_m.y(), c.grid.max_m.z()};
    }
    // --minutes alone: the run is as long as asked (10 M samples ended a 5-minute run after 25 s
    // with the map 0.15 % full). A --part needs a defined total to split.
    if (g->minutes > 0 && gen->count("--samples") == 0 && !g->coarse && g->part.empty())
      g->samples = GenerationOptions::kUnlimited;
    rc = guarded([&] { return generate(*g, stop); });
  });
}

void add_merge(CLI::App* r, int& rc) {
  auto merge_in = std::make_shared<std::vector<std::string>>();
  auto merge_out = std::make_shared<std::string>();
  auto* merge =
      r->add_subcommand("merge", "cell-wise maximum of maps (of one robot, end effector, grid)");
  merge->add_option("maps", *merge_in, "map files")->required()->check(CLI::ExistingFile);
  merge->add_option("-o,--out", *merge_out, "result")->required();
  merge->callback([merge_in, merge_out, &rc] {
    rc = guarded([&] {
      ReachabilityMap m = ReachabilityMap::load(merge_in->front());
      for (std::size_t i = 1; i < merge_in->size(); ++i)
        m.merge(ReachabilityMap::load((*merge_in)[i]));
      m.save(*merge_out);
      std::fprintf(stderr, "merged %zu maps into %s: %llu cells filled\n", merge_in->size(),
                   merge_out->c_str(), static_cast<unsigned long long>(m.filled()));
      return kExitOk;
    });
  });
}

void add_fuse(CLI::App* r, int& rc) {
  auto fuse_in = std::make_shared<std::vector<std::string>>();
  auto fuse_out = std::make_shared<std::string>();
  auto fuse_op = std::make_shared<std::string>("product");
  auto fuse_w = std::make_shared<std::vector<double>>();
  auto* fuse = r->add_subcommand("fuse", "fuse maps: product (Eq. 3), weighted or min");
  fuse->add_option("maps", *fuse_in, "map files")->required()->check(CLI::ExistingFile);
  fuse->add_option("-o,--out", *fuse_out, "result")->required();
  fuse->add_option("--op", *fuse_op, "product, weighted or min")
      ->check(CLI::IsMember({"product", "weighted", "min"}))
      ->capture_default_str();
  fuse->add_option("--weights", *fuse_w, "weights of --op weighted, one per map")
      ->check(finite_range(0, 1000, "a weight"));
  fuse->callback([=, &rc] {
    rc = guarded([&] {
      std::vector<ReachabilityMap> maps;
      for (const auto& f : *fuse_in) maps.push_back(ReachabilityMap::load(f));
      std::vector<const ReachabilityMap*> ptrs;
      for (const auto& m : maps) ptrs.push_back(&m);
      ReachabilityMap out = *fuse_op == "product" ? fuse_product(ptrs)
                            : *fuse_op == "min"   ? fuse_min(ptrs)
                                                  : fuse_weighted(ptrs, *fuse_w);
      out.save(*fuse_out);
      std::fprintf(stderr, "fused %zu maps (%s) into %s: %llu cells filled\n", maps.size(),
                   fuse_op->c_str(), fuse_out->c_str(),
                   static_cast<unsigned long long>(out.filled()));
      return kExitOk;
    });
  });
}

void add_info(CLI::App* r, int& rc) {
  auto info_path = std::make_shared<std::string>();
  auto info_json = std::make_shared<bool>(false);
  auto* inf = r->add_subcommand("info", "header, grid, fill and quality histogram of a map");
  inf->add_option("map", *info_path, "map file")->required();
  inf->add_flag("--json", *info_json, "JSON output");
  inf->callback([=, &rc] { rc = guarded([&] { return info(*info_path, *info_json); }); });
}

void add_slice(CLI::App* r, int& rc) {
  auto sl = std::make_shared<SliceArgs>();
  auto* slc = r->add_subcommand("slice", "PNG heat map of a plane through a map (like Fig. 3/4)");
  slc->add_option("map", sl->map, "map file")->required();
  slc->add_option("-o,--out", sl->out, "PNG file")->required();
  slc->add_option("--normal", sl->normal, "the plane's normal axis: x, y or z")
      ->capture_default_str();
  slc->add_option("--at", sl->value, "the plane's coordinate along the normal (m)")
      ->capture_default_str();
  slc->add_option("--axis", sl->axis,
                  "best over an orientation set: TCP axis x, y or z along --direction (default: "
                  "all orientations)");
  slc->add_option("--direction", sl->direction, "x,y,z")->capture_default_str();
  slc->add_option("--scale", sl->scale, "pixels per cell")->capture_default_str();
  slc->add_flag("--normalize", sl->normalize,
                "scale the slice's qualities to the full range [0, 1] (Fig. 4)");
  slc->add_option("--robot", sl->robot,
                  "the map's robot description YAML: its soles drawn on the figure")
      ->check(CLI::ExistingFile);
  slc->add_flag("--plain", sl->plain,
                "the heat map alone, one cell per --scale pixels (default: framed with a title, "
                "metre axes, S's origin, the soles with --robot, and a colour bar)");
  slc->callback([sl, &rc] { rc = guarded([&] { return slice(*sl); }); });
}

void add_query(CLI::App* r, int& rc) {
  auto q = std::make_shared<QueryArgs>();
  auto* qry = r->add_subcommand(
      "query", "quality of a pose, or Eq. 5 at a point with an axis along a direction");
  qry->add_option("map", q->map, "map file")->required();
  auto* pose = qry->add_option("--pose", q->pose, "x,y,z,qx,qy,qz,qw in the stance frame");
  auto* point = qry->add_option("--point", q->point, "x,y,z in the stance frame (Eq. 5)");
  pose->excludes(point);
  qry->add_option("--axis", q->axis, "TCP axis aligned with --direction: x, y or z")
      ->capture_default_str();
  qry->add_option("--direction", q->direction, "x,y,z")->capture_default_str();
  qry->add_flag("--json", q->json, "JSON output");
  qry->callback([q, &rc] {
    rc = guarded([&] {
      if (q->pose.empty() && q->point.empty())
        throw std::invalid_argument("give --pose or --point");
      return query(*q);
    });
  });
}

}  // namespace

void add_reachability_commands(CLI::App& app, int& rc, const std::atomic<bool>& stop) {
  auto* r = app.add_subcommand("reachability", "extended reachability maps (Sec. 2 of the paper)");
  r->require_subcommand(1);
  add_generate(r, rc, stop);
  add_merge(r, rc);
  add_fuse(r, rc);
  add_info(r, rc);
  add_slice(r, rc);
  add_query(r, rc);
}

}  // namespace afford::cli
