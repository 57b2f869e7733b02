// Latency of the segmentation (planes and cylinders) on 640x480-class organized clouds: the shipped
// scenes (rendered with noise) and the real scans ($AFFORD_TEST_DATA/pointclouds, when set), side
// by side in one run with two plain PCL pipelines (docs/performance.md: organized multi-plane
// segmentation; region growing + RANSAC). One thread; median and p95 over --repeat runs per cloud.
//
//   AFFORD_TEST_DATA=... build/bin/perception_bench [--repeat 21] [--pcl-repeat 5]
//   [--no-region-growing] [--cape PATH_TO_cape_pcd]
//
// --cape: CAPE (Proenca & Gao, IROS 2018; a harness that times its process() on PCD files, with
// its planes and cylinders as JSON) on each cloud right after ours, in the same run (the rendered
// scenes through a temporary PCD file), and the ratio of the two medians. Then the plane accuracy
// of both on the scenes' ground truth: every visible planar face (the accuracy test's criteria)
// matched to each one's planes by the same geometric rule, and afford's also by its pixels.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>
#include <pcl/ModelCoefficients.h>
#include <pcl/features/integral_image_normal.h>
#include <pcl/features/normal_3d.h>
#include <pcl/filters/extract_indices.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/organized_multi_plane_segmentation.h>
#include <pcl/segmentation/region_growing.h>
#include <pcl/segmentation/sac_segmentation.h>
#include <pcl/surface/convex_hull.h>
#include <sys/wait.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <afford/perception/io.hpp>
#include <afford/perception/segmentation.hpp>
#include <afford/perception/sim_view.hpp>
#include <afford/sim/camera.hpp>
#include <afford/sim/raycast.hpp>
#include <afford/sim/scene.hpp>

#include "real_scans.hpp"
#include "scene_accuracy.hpp"

namespace {

namespace per = afford::perception;
using Clock = std::chrono::steady_clock;
using PointCloud = pcl::PointCloud<pcl::PointXYZ>;

struct Input {
  std::string name;
  std::string path;  // the cloud's PCD file: a real scan's, or a rendered view's temporary one
  bool rendered = false;
  per::Cloud cloud;
  Eigen::Vector3d up;
  // Rendered views: the scene, the camera, the faces it shows.
  std::shared_ptr<const afford::sim::Scene> scene;
  std::string camera;
  std::vector<afford::test::VisibleFace> faces;
};

// A temporary folder, removed with what it holds.
struct TempDir {
  std::string path;
  TempDir() {
    std::string tmpl =
        (std::filesystem::temp_directory_path() / "perception_bench.XXXXXX").string();
    if (mkdtemp(tmpl.data()) == nullptr)
      throw std::runtime_error("perception_bench: mkdtemp failed");
    path = tmpl;
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
};

struct Stats {
  double median = 0, p95 = 0;
};

Stats stats(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  if (v.empty()) return {};
  return {v[v.size() / 2],
          v[std::min(v.size() - 1, static_cast<size_t>(0.95 * static_cast<double>(v.size())))]};
}

template <class F>
double time_ms(F&& f) {
  const auto t0 = Clock::now();
  f();
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

PointCloud::Ptr to_pcl(const per::Cloud& c) {
  auto pc = std::make_shared<PointCloud>();
  pc->width = c.width;
  pc->height = c.height;
  pc->is_dense = false;
  pc->resize(c.size());
  pc->width = c.width;
  pc->height = c.height;
  for (size_t i = 0; i < c.size(); ++i)
    (*pc)[i] = pcl::PointXYZ(c.points_S[i].x(), c.points_S[i].y(), c.points_S[i].z());
  return pc;
}

// PCL 1: integral-image normals + organized multi-plane segmentation + refinement + 2D hulls
// (planes only).
int pcl_organized_planes(const PointCloud::Ptr& pc) {
  auto normals = std::make_shared<pcl::PointCloud<pcl::Normal>>();
  pcl::IntegralImageNormalEstimation<pcl::PointXYZ, pcl::Normal> ne;
  ne.setNormalEstimationMethod(ne.COVARIANCE_MATRIX);
  ne.setMaxDepthChangeFactor(0.02f);
  ne.setNormalSmoothingSize(10.0f);
  ne.setInputCloud(pc);
  ne.compute(*normals);
  pcl::OrganizedMultiPlaneSegmentation<pcl::PointXYZ, pcl::Normal, pcl::Label> mps;
  mps.setMinInliers(1000);
  mps.setAngularThreshold(3.0 * M_PI / 180.0);
  mps.setDistanceThreshold(0.02);
  mps.setInputNormals(normals);
  mps.setInputCloud(pc);
  std::vector<pcl::PlanarRegion<pcl::PointXYZ>,
              Eigen::aligned_allocator<pcl::PlanarRegion<pcl::PointXYZ>>>
      regions;
  std::vector<pcl::ModelCoefficients> coeffs;
  std::vector<pcl::PointIndices> inliers, label_indices, boundary;
  auto labels = std::make_shared<pcl::PointCloud<pcl::Label>>();
  mps.segmentAndRefine(regions, coeffs, inliers, labels, label_indices, boundary);
  for (const auto& r : regions) {  // 2D hulls of the region contours
    auto contour = std::make_shared<PointCloud>();
    for (const auto& p : r.getContour()) contour->push_back(p);
    if (contour->size() < 3) continue;
    pcl::ConvexHull<pcl::PointXYZ> hull;
    hull.setDimension(2);
    hull.setInputCloud(contour);
    PointCloud out;
    hull.reconstruct(out);
  }
  return static_cast<int>(regions.size());
}

// PCL 2: voxel grid 1 cm + normals + region growing + a plane fit per region + iterative RANSAC
// cylinders on the points no plane explains.
std::pair<int, int> pcl_region_growing(const PointCloud::Ptr& pc) {
  auto finite = std::make_shared<PointCloud>();
  for (const auto& p : *pc) {
    if (std::isfinite(p.x) && (p.x != 0 || p.y != 0 || p.z != 0)) finite->push_back(p);
  }
  auto cloud = std::make_shared<PointCloud>();
  pcl::VoxelGrid<pcl::PointXYZ> vg;
  vg.setInputCloud(finite);
  vg.setLeafSize(0.01f, 0.01f, 0.01f);
  vg.filter(*cloud);
  auto tree = std::make_shared<pcl::search::KdTree<pcl::PointXYZ>>();
  auto normals = std::make_shared<pcl::PointCloud<pcl::Normal>>();
  pcl::NormalEstimation<pcl::PointXYZ, pcl::Normal> ne;
  ne.setSearchMethod(tree);
  ne.setInputCloud(cloud);
  ne.setKSearch(20);
  ne.compute(*normals);
  pcl::RegionGrowing<pcl::PointXYZ, pcl::Normal> rg;
  rg.setMinClusterSize(100);
  rg.setSearchMethod(tree);
  rg.setNumberOfNeighbours(20);
  rg.setInputCloud(cloud);
  rg.setInputNormals(normals);
  rg.setSmoothnessThreshold(3.0f / 180.0f * static_cast<float>(M_PI));
  rg.setCurvatureThreshold(1.0f);
  std::vector<pcl::PointIndices> clusters;
  rg.extract(clusters);
  std::vector<bool> in_plane(cloud->size(), false);
  int planes = 0;
  for (const auto& c : clusters) {
    pcl::SACSegmentation<pcl::PointXYZ> seg;
    seg.setModelType(pcl::SACMODEL_PLANE);
    seg.setMethodType(pcl::SAC_RANSAC);
    seg.setDistanceThreshold(0.02);
    seg.setInputCloud(cloud);
    auto idx = std::make_shared<pcl::PointIndices>(c);
    seg.setIndices(idx);
    pcl::PointIndices inl;
    pcl::ModelCoefficients m;
    seg.segment(inl, m);
    if (inl.indices.size() > 0.8 * c.indices.size()) {
      ++planes;
      for (int i : inl.indices) in_plane[i] = true;
    }
  }
  auto rest = std::make_shared<PointCloud>();
  auto rest_n = std::make_shared<pcl::PointCloud<pcl::Normal>>();
  for (size_t i = 0; i < cloud->size(); ++i) {
    if (!in_plane[i]) {
      rest->push_back((*cloud)[i]);
      rest_n->push_back((*normals)[i]);
    }
  }
  int cylinders = 0;
  while (rest->size() > 100 && cylinders < 30) {
    pcl::SACSegmentationFromNormals<pcl::PointXYZ, pcl::Normal> seg;
    seg.setOptimizeCoefficients(true);
    seg.setModelType(pcl::SACMODEL_CYLINDER);
    seg.setMethodType(pcl::SAC_RANSAC);
    seg.setNormalDistanceWeight(0.1);
    seg.setMaxIterations(1000);
    seg.setDistanceThreshold(0.01);
    seg.setRadiusLimits(0.01, 0.25);
    seg.setInputCloud(rest);
    seg.setInputNormals(rest_n);
    pcl::PointIndices::Ptr inl(new pcl::PointIndices);
    pcl::ModelCoefficients m;
    seg.segment(*inl, m);
    if (inl->indices.size() < 100) break;
    ++cylinders;
    pcl::ExtractIndices<pcl::PointXYZ> ex;
    ex.setInputCloud(rest);
    ex.setIndices(inl);
    ex.setNegative(true);
    auto r2 = std::make_shared<PointCloud>();
    ex.filter(*r2);
    pcl::ExtractIndices<pcl::Normal> exn;
    exn.setInputCloud(rest_n);
    exn.setIndices(inl);
    exn.setNegative(true);
    auto n2 = std::make_shared<pcl::PointCloud<pcl::Normal>>();
    exn.filter(*n2);
    rest = r2;
    rest_n = n2;
  }
  return {planes, cylinders};
}

// CAPE's JSON line for one PCD file (cape_pcd FILE --repeat N --up X,Y,Z), or null when it failed
// or cannot take the file (e.g. 512x424 is no multiple of its 20 px cell). Its stdout is read
// through a pipe; no shell.
nlohmann::json run_cape(const std::string& cape, const std::string& file, const Eigen::Vector3d& up,
                        int repeat) {
  const std::vector<std::string> args = {cape,
                                         "--repeat",
                                         std::to_string(repeat),
                                         "--up",
                                         fmt::format("{},{},{}", up.x(), up.y(), up.z()),
                                         file};
  // The pipe's two ends, closed on every path.
  struct Fd {
    int fd = -1;
    ~Fd() {
      if (fd >= 0) close(fd);
    }
  } read_end, write_end;
  int ends[2];
  if (pipe(ends) != 0) return nullptr;
  read_end.fd = ends[0];
  write_end.fd = ends[1];
  const pid_t pid = fork();
  if (pid == 0) {
    dup2(write_end.fd, STDOUT_FILENO);
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(cape.c_str(), argv.data());
    _exit(127);
  }
  close(std::exchange(write_end.fd, -1));  // so that the read ends when the child exits
  std::string text;
  char buf[4096];
  for (ssize_t n; (n = read(read_end.fd, buf, sizeof buf)) > 0;)
    text.append(buf, static_cast<size_t>(n));
  if (pid > 0) waitpid(pid, nullptr, 0);
  const auto j = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded() || !j.contains("median_ms")) {
    fmt::print(stderr, "perception_bench: CAPE on {}: {}\n", file,
               j.is_object() && j.contains("error") ? j["error"].get<std::string>() : text);
    return nullptr;
  }
  return j;
}

// One cloud's row: afford's timings and stage split, CAPE's (real scans, with --cape), PCL's.
struct Row {
  Stats afford;
  double cape_ratio = 0;  // afford's median / CAPE's; 0: CAPE not run
  std::string cells;      // the table's cells after the size, joined with " | "
  std::vector<afford::test::PlaneFit> afford_planes, cape_planes;
  bool cape_ran = false;
};

std::vector<afford::test::PlaneFit> planes_of(const per::SegmentationResult& r) {
  std::vector<afford::test::PlaneFit> out;
  for (const auto& p : r.primitives) {
    if (p.type == per::PrimitiveType::plane) out.push_back({p.normal_S, p.offset_m, p.centroid_S});
  }
  return out;
}

std::vector<afford::test::PlaneFit> planes_of(const nlohmann::json& cape) {
  std::vector<afford::test::PlaneFit> out;
  for (const auto& p : cape["planes"]) {
    const auto n = p["normal"].get<std::vector<double>>();
    const auto c = p["centroid_m"].get<std::vector<double>>();
    out.push_back({Eigen::Vector3d(n[0], n[1], n[2]).normalized(), p["d_m"].get<double>(),
                   Eigen::Vector3d(c[0], c[1], c[2])});
  }
  return out;
}

Row bench_one(const Input& in, int repeat, int pcl_repeat, bool region_growing,
              const std::string& cape) {
  per::Segmenter seg;
  std::vector<double> t, t_grow, t_refine, t_hulls, t_cyl;
  per::SegmentationResult r;
  for (int k = 0; k < repeat; ++k) {
    r = seg.segment(in.cloud, in.up);
    t.push_back(r.timing.total);
    t_grow.push_back(r.timing.prepare + r.timing.cells + r.timing.grow);
    t_refine.push_back(r.timing.refine);
    t_hulls.push_back(r.timing.hulls);
    t_cyl.push_back(r.timing.cylinders);
  }
  Row row;
  row.afford = stats(t);
  int np = 0, nc = 0;
  for (const auto& p : r.primitives) (p.type == per::PrimitiveType::plane ? np : nc)++;
  row.afford_planes = planes_of(r);
  std::string cape_cells = "- | - | -";
  if (!cape.empty() && !in.path.empty()) {
    if (const auto j = run_cape(cape, in.path, in.up, repeat); !j.is_null()) {
      const double cape_ms = j["median_ms"].get<double>();
      row.cape_ratio = row.afford.median / cape_ms;
      row.cape_planes = planes_of(j);
      row.cape_ran = true;
      cape_cells = fmt::format("{:.2f} | {:.1f}x | {} / {}", cape_ms, row.cape_ratio,
                               j["planes"].size(), j["cylinders"].size());
    }
  }
  const auto pc = to_pcl(in.cloud);
  std::vector<double> tp;
  for (int k = 0; k < pcl_repeat; ++k) tp.push_back(time_ms([&] { pcl_organized_planes(pc); }));
  const int pcl_planes = pcl_organized_planes(pc);
  std::string rg = "- | -";
  if (region_growing) {
    std::pair<int, int> counts;
    const double ms = time_ms([&] { counts = pcl_region_growing(pc); });
    rg = fmt::format("{:.0f} | {} / {}", ms, counts.first, counts.second);
  }
  row.cells = fmt::format(
      "{:.1f} | {:.1f} | {} / {} | {:.1f} / {:.1f} / {:.1f} / {:.1f} | {} | {:.1f} | {} | {}",
      row.afford.median, row.afford.p95, np, nc, stats(t_grow).median, stats(t_refine).median,
      stats(t_hulls).median, stats(t_cyl).median, cape_cells, stats(tp).median, pcl_planes, rg);
  return row;
}

// The shipped scenes' views, rendered with noise (seed 7); with a folder, each also as a PCD file
// in it, for CAPE.
std::vector<Input> scene_inputs(const std::string& scenes, const TempDir* pcd_dir) {
  std::vector<Input> inputs;
  for (const char* s : {"staircase", "table", "swing-door"}) {
    auto scene = std::make_shared<const afford::sim::Scene>(
        afford::sim::Scene::load(scenes + "/" + s + ".yaml"));
    const afford::sim::RayCaster rc(*scene);
    const afford::sim::Camera cam;
    for (const auto& v : scene->cameras) {
      Input in;
      in.name = fmt::format("{} {}", s, v.name);
      in.rendered = true;
      const afford::sim::DepthFrame frame = cam.render(rc, v.X_WC, 7);
      in.cloud = afford::perception::to_cloud(frame, "");
      in.up = afford::perception::up_in_camera(*scene, v.X_WC);
      in.faces = afford::test::visible_planar_faces(*scene, v.name, frame);
      in.scene = scene;
      in.camera = v.name;
      if (pcd_dir) {
        in.path = fmt::format("{}/{}_{}.pcd", pcd_dir->path, s, v.name);
        per::save_pcd(in.cloud, in.path);
      }
      inputs.push_back(std::move(in));
    }
  }
  return inputs;
}

// The real scans of $AFFORD_TEST_DATA/pointclouds (none without it).
std::vector<Input> real_inputs(const char* real) {
  std::vector<Input> inputs;
  if (!real) {
    fmt::print(stderr,
               "perception_bench: AFFORD_TEST_DATA is not set: the shipped scenes only "
               "(the real scans: bash scripts/fetch-test-data.sh)\n");
    return inputs;
  }
  for (const auto& scan : afford::testing::real_scans_up()) {
    Input in;
    in.name = scan.file;
    in.path = std::string(real) + "/pointclouds/" + in.name;
    in.cloud = per::load_cloud(in.path);
    in.up = scan.up;
    inputs.push_back(std::move(in));
  }
  return inputs;
}

// The latency table, one row per cloud, and its summary lines.
std::vector<Row> timing_table(const std::vector<Input>& inputs, int repeat, int pcl_repeat,
                              bool region_growing, const std::string& cape) {
  fmt::print(
      "| cloud | size | afford median (ms) | afford p95 (ms) | planes / cylinders | stage medians: "
      "cells+grow / refine / hulls / cylinders (ms) | CAPE median (ms) | afford / CAPE | CAPE "
      "planes / cylinders | PCL OMPS planes median (ms) | planes | PCL RG + RANSAC (ms) | planes / "
      "cylinders |\n");
  constexpr int kColumns = 13;
  fmt::print("|");
  for (int k = 0; k < kColumns; ++k) fmt::print(" --- |");
  fmt::print("\n");
  std::vector<Row> rows;
  std::vector<double> medians_scenes, medians_real, ratios_scenes, ratios_real;
  for (const auto& in : inputs) {
    rows.push_back(bench_one(in, repeat, pcl_repeat, region_growing, cape));
    const Row& row = rows.back();
    (in.rendered ? medians_scenes : medians_real).push_back(row.afford.median);
    if (row.cape_ratio > 0) (in.rendered ? ratios_scenes : ratios_real).push_back(row.cape_ratio);
    fmt::print("| {} | {}x{} | {} |\n", in.name, in.cloud.width, in.cloud.height, row.cells);
    std::fflush(stdout);
  }
  const auto ratio = [](const std::vector<double>& r) {
    return r.empty() ? std::string("-") : fmt::format("{:.1f}x", stats(r).median);
  };
  if (!ratios_scenes.empty() || !ratios_real.empty())
    fmt::print("\nafford / CAPE, median over the clouds CAPE takes: scenes {}, real scans {}\n",
               ratio(ratios_scenes), ratio(ratios_real));
  fmt::print("\nmedian of the medians: scenes {:.1f} ms, real scans {:.1f} ms\n",
             stats(medians_scenes).median, stats(medians_real).median);
  return rows;
}

// One segmenter's matches on one view: faces found within tolerance, and the errors of those a
// plane lay on.
struct Accuracy {
  int found = 0;
  std::vector<double> normal_deg, offset_mm;
  void add(const afford::test::FaceMatch& m) {
    found += m.found;
    if (m.plane < 0) return;
    normal_deg.push_back(m.normal_deg);
    offset_mm.push_back(m.offset_m * 1e3);
  }
  std::string cells(size_t faces) const {
    return fmt::format("{} of {} | {:.2f} | {:.1f}", found, faces, stats(normal_deg).median,
                       stats(offset_mm).median);
  }
};

// The plane accuracy of afford and CAPE on the scenes' ground truth (3 deg, 2 cm, as the accuracy
// test holds afford to).
void accuracy_table(const std::vector<Input>& inputs, const std::vector<Row>& rows) {
  fmt::print(
      "\n| view | visible faces | afford by its pixels (the accuracy test) | afford by geometry | "
      "normal error median (deg) | offset error median (mm) | CAPE by geometry | normal error "
      "median (deg) | offset error median (mm) |\n| --- | --- | --- | --- | --- | --- | --- | --- "
      "| --- |\n");
  Accuracy all_afford, all_cape;
  size_t all_faces = 0;
  int all_pixels = 0;
  for (size_t k = 0; k < inputs.size(); ++k) {
    const Input& in = inputs[k];
    if (!in.rendered || !rows[k].cape_ran) continue;
    const auto rep = afford::test::check_view(*in.scene, in.camera, {}, {}, /*seed=*/7);
    int by_pixels = 0;
    for (const auto& c : rep.checks) by_pixels += !c.cylinder && c.found;
    Accuracy afford, cape;
    for (const auto& f : in.faces) {
      const auto a = afford::test::match_face(f, rows[k].afford_planes);
      const auto c = afford::test::match_face(f, rows[k].cape_planes);
      afford.add(a);
      all_afford.add(a);
      cape.add(c);
      all_cape.add(c);
    }
    all_faces += in.faces.size();
    all_pixels += by_pixels;
    fmt::print("| {} | {} | {} | {} | {} |\n", in.name, in.faces.size(), by_pixels,
               afford.cells(in.faces.size()), cape.cells(in.faces.size()));
  }
  fmt::print("| all | {} | {} | {} | {} |\n", all_faces, all_pixels, all_afford.cells(all_faces),
             all_cape.cells(all_faces));
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"perception latency: afford vs CAPE and plain PCL pipelines"};
  int repeat = 21, pcl_repeat = 5;
  bool no_rg = false;
  const std::string scenes = AFFORD_SCENES_DIR;
  app.add_option("--repeat", repeat, "runs of our segmentation per cloud")->capture_default_str();
  app.add_option("--pcl-repeat", pcl_repeat,
                 "runs of PCL's organized multi-plane pipeline per cloud")
      ->capture_default_str();
  app.add_flag("--no-region-growing", no_rg,
               "skip PCL's region growing + RANSAC pipeline (seconds per cloud)");
  std::string cape;
  app.add_option("--cape", cape,
                 "CAPE's cape_pcd harness, run on each cloud in the same run; adds the plane "
                 "accuracy of both on the scenes' ground truth")
      ->check(CLI::ExistingFile);
  CLI11_PARSE(app, argc, argv);

  const std::unique_ptr<TempDir> pcd_dir = cape.empty() ? nullptr : std::make_unique<TempDir>();
  std::vector<Input> inputs = scene_inputs(scenes, pcd_dir.get());
  for (auto& in : real_inputs(std::getenv("AFFORD_TEST_DATA"))) inputs.push_back(std::move(in));
  const std::vector<Row> rows = timing_table(inputs, repeat, pcl_repeat, !no_rg, cape);
  if (!cape.empty()) accuracy_table(inputs, rows);
  return 0;
}
