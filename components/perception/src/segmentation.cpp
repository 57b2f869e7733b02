#include <afford/perception/segmentation.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>
#include <numeric>
#include <unordered_map>

#include <fmt/format.h>
#include <Eigen/Eigenvalues>

#include <afford/core/random.hpp>

#include "geometry.hpp"

namespace afford::perception {

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
// cos(80 deg): structured-light and time-of-flight sensors return (almost) nothing from surfaces
// seen at steeper incidence, so a cell "normal" that steep is noise.
constexpr double kMinCosIncidence = 0.17;
using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

struct PlaneFit {
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  Eigen::Matrix3d axes =
      Eigen::Matrix3d::Identity();  // columns: eigenvectors, ascending eigenvalues
  Eigen::Vector3d eigenvalues = Eigen::Vector3d::Zero();
  double rms = 0;  // RMS distance to the plane
};

PlaneFit fit(const Moments& m, bool accurate) {
  PlaneFit f;
  f.centroid = m.s / m.n;
  const Eigen::Matrix3d C = m.covariance();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
  if (accurate) {
    es.compute(C);
  } else {
    es.computeDirect(C);
  }
  f.axes = es.eigenvectors();
  f.eigenvalues = es.eigenvalues().cwiseMax(0.0);
  f.normal = f.axes.col(0);
  f.rms = std::sqrt(f.eigenvalues[0]);
  return f;
}

struct Cell {
  Moments m;
  PlaneFit plane;
  double range = 0;  // of the centroid
  bool planar = false;
  int region = -1;
};

struct Region {
  Moments m;
  PlaneFit plane;
  int cells = 0;
};

// The image grid of one call: the (organized) cloud, its size and the cells over it.
struct Grid {
  const Cloud* cloud = nullptr;
  int W = 0, H = 0;
  size_t N = 0;
  int c = 0, CW = 0, CH = 0;  // cell size (px) and the cell grid
  Eigen::Vector3d vp = Eigen::Vector3d::Zero();
  const std::vector<Eigen::Vector3f>& pts() const { return cloud->points_S; }
  Grid(const Cloud& cl, int cell_px)
      : cloud(&cl),
        W(static_cast<int>(cl.width)),
        H(static_cast<int>(cl.height)),
        N(static_cast<size_t>(W) * H),
        c(cell_px),
        CW((W + c - 1) / c),
        CH((H + c - 1) / c),
        vp(cl.viewpoint_S.cast<double>()) {}
};

// The regions after the pixel refinement: their moments, fits and the union-find of the merges.
struct Merged {
  std::vector<Moments> pm;
  std::vector<PlaneFit> pf;
  std::vector<int> parent;
  int root(int x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  }
};

void check_input(const Cloud& input, const Eigen::Vector3d& up_in) {
  if (!up_in.allFinite() || up_in.norm() < 1e-6) {
    throw InputError(fmt::format("gravity/up vector ({}, {}, {}) is zero or not finite", up_in.x(),
                                 up_in.y(), up_in.z()));
  }
  if (input.points_S.empty()) throw InputError("empty point cloud");
  if (static_cast<size_t>(input.width) * std::max<uint32_t>(input.height, 1) !=
      input.points_S.size()) {
    throw InputError(fmt::format("point cloud of {} points does not match its size {} x {}",
                                 input.points_S.size(), input.width, input.height));
  }
}

// The range of a point the segmentation uses (finite, not (0, 0, 0), within the range limits),
// seen from the viewpoint; NaN for any other. Without branches, as the validity pass sees every
// pixel: a NaN or infinite coordinate fails both range comparisons, (0, 0, 0) is the invalid
// marker.
float usable_range(const Eigen::Vector3f& p, const Eigen::Vector3f& viewpoint_S,
                   const SegmentationParams& P) {
  const bool marker = (p.x() == 0.0f) & (p.y() == 0.0f) & (p.z() == 0.0f);
  const float r = (p - viewpoint_S).norm();
  const bool ok = !marker & (r >= P.min_range_m) & (r <= P.max_range_m);
  return ok ? r : std::numeric_limits<float>::quiet_NaN();
}

// An unorganized cloud's usable points: its own, not the range image's pixels (a pixel may hold
// an interpolated point: 460 of 400 input points were reported valid).
int usable_points(const Cloud& c, const SegmentationParams& P) {
  return static_cast<int>(std::count_if(c.points_S.begin(), c.points_S.end(), [&](const auto& p) {
    return !std::isnan(usable_range(p, c.viewpoint_S, P));
  }));
}

}  // namespace

// The segmenter's scratch data (reused from call to call) and the stages that fill it.
struct Segmenter::Scratch {
  std::vector<uint8_t> valid;
  std::vector<float> range;
  std::vector<Cell> cells;
  std::vector<Region> regions;
  std::vector<int32_t> label;  // per pixel: region (during planes), then primitive index
  std::vector<int32_t> queue;
  std::vector<int32_t> comp;  // per sub-grid pixel: component id

  // Valid points (finite, within the range limits) and their ranges; returns their count.
  int mark_valid(const Grid& g, const SegmentationParams& P) {
    valid.assign(g.N, 0);
    range.assign(g.N, 0.0f);
    const Eigen::Vector3f vp = g.cloud->viewpoint_S;
    const Eigen::Vector3f* pts = g.pts().data();
    int n_valid = 0;
    for (size_t i = 0; i < g.N; ++i) {
      const float r = usable_range(pts[i], vp, P);
      const bool ok = !std::isnan(r);
      valid[i] = ok;
      range[i] = ok ? r : 0.0f;
      n_valid += ok;
    }
    return n_valid;
  }

  // Cell plane fits.
  void fit_cells(const Grid& g, const SegmentationParams& P) {
    cells.assign(static_cast<size_t>(g.CW) * g.CH, Cell{});
    for (int cy = 0; cy < g.CH; ++cy) {
      for (int cx = 0; cx < g.CW; ++cx) fit_cell(g, P, cx, cy);
    }
  }

  void fit_cell(const Grid& g, const SegmentationParams& P, int cx, int cy) {
    const int c = g.c;
    Cell& cell = cells[cy * g.CW + cx];
    const int u1 = std::min(g.W, (cx + 1) * c), v1 = std::min(g.H, (cy + 1) * c);
    // Moments relative to the first valid point keep the sums well-conditioned.
    Eigen::Vector3d ref = Eigen::Vector3d::Zero();
    bool have_ref = false;
    Moments m;
    for (int v = cy * c; v < v1; ++v) {
      for (int u = cx * c; u < u1; ++u) {
        const size_t i = static_cast<size_t>(v) * g.W + u;
        if (!valid[i]) continue;
        const Eigen::Vector3d p = g.pts()[i].cast<double>();
        if (!have_ref) {
          ref = p;
          have_ref = true;
        }
        m.add(p - ref);
      }
    }
    const int area = (u1 - cx * c) * (v1 - cy * c);
    if (m.n < std::max(3.0, P.cell_min_valid * area)) return;
    cell.plane = fit(m, false);
    cell.plane.centroid += ref;
    // Back to absolute moments for merging.
    cell.m.n = m.n;
    cell.m.s = m.s + m.n * ref;
    cell.m.ss = m.ss + m.s * ref.transpose() + ref * m.s.transpose() + m.n * ref * ref.transpose();
    cell.range = (cell.plane.centroid - g.vp).norm();
    // Only the RMS decides: at 3 m the noise is as large as a cell's extent (12.8 mm vs 57 mm), so
    // eigenvalue ratios say little, while the normal of 100 points is still good to ~5 deg. A
    // normal almost perpendicular to the line of sight means the noise along the ray exceeds the
    // cell's extent (far cells), not a surface seen edge-on: depth sensors return nothing there.
    const Eigen::Vector3d ray = (cell.plane.centroid - g.vp).normalized();
    cell.planar = cell.plane.rms <= P.cell_max_rms_sigmas * P.sigma(cell.range) &&
                  std::abs(cell.plane.normal.dot(ray)) >= kMinCosIncidence;
  }

  // Region growing over planar cells, best cells first.
  void grow_regions(const Grid& g, const SegmentationParams& P) {
    std::vector<int> order;
    for (int i = 0; i < g.CW * g.CH; ++i) {
      if (cells[i].planar) order.push_back(i);
    }
    std::sort(order.begin(), order.end(), [&](int a, int b) {
      const Cell &ca = cells[a], &cb = cells[b];
      return ca.plane.rms / P.sigma(ca.range) < cb.plane.rms / P.sigma(cb.range);
    });
    regions.clear();
    for (int seed : order) {
      if (cells[seed].region < 0) grow_region(g, P, seed);
    }
  }

  void grow_region(const Grid& g, const SegmentationParams& P, int seed) {
    const double cos_grow = std::cos(P.grow_angle_deg * kDeg);
    const int rid = static_cast<int>(regions.size());
    regions.push_back(Region{});
    Region& R = regions.back();
    R.m = cells[seed].m;
    R.plane = cells[seed].plane;
    R.cells = 1;
    cells[seed].region = rid;
    queue.clear();
    queue.push_back(seed);
    for (size_t qi = 0; qi < queue.size(); ++qi) {
      const int ci = queue[qi];
      const int cx = ci % g.CW, cy = ci / g.CW;
      const int nb[4][2] = {{cx - 1, cy}, {cx + 1, cy}, {cx, cy - 1}, {cx, cy + 1}};
      for (const auto& q : nb) {
        if (q[0] < 0 || q[1] < 0 || q[0] >= g.CW || q[1] >= g.CH) continue;
        const int ni = q[1] * g.CW + q[0];
        Cell& nc = cells[ni];
        if (!nc.planar || nc.region >= 0) continue;
        if (std::abs(nc.plane.normal.dot(R.plane.normal)) < cos_grow) continue;
        const double dist = std::abs(R.plane.normal.dot(nc.plane.centroid - R.plane.centroid));
        if (dist > P.grow_distance_sigmas * P.sigma(nc.range)) continue;
        nc.region = rid;
        R.m.add(nc.m);
        ++R.cells;
        // Refit often while the region is small, then every 8 cells (the plane settles quickly).
        if (R.cells <= 8 || R.cells % 8 == 0) R.plane = fit(R.m, false);
        queue.push_back(ni);
      }
    }
    R.plane = fit(R.m, false);
  }

  // Pixel-level refinement: members of region cells near the region's plane, then growth into
  // neighbouring pixels that are near the plane and continuous in depth.
  void label_pixels(const Grid& g, const SegmentationParams& P) {
    label.assign(g.N, -1);
    const int n_regions = static_cast<int>(regions.size());
    std::vector<Eigen::Vector4d> planes(n_regions);  // (n, d)
    std::vector<bool> candidate(n_regions, false);
    for (int r = 0; r < n_regions; ++r) {
      const auto& pl = regions[r].plane;
      planes[r] << pl.normal, -pl.normal.dot(pl.centroid);
      candidate[r] = regions[r].cells >= 2;
    }
    const auto near_plane = [&](int r, size_t i) {
      const Eigen::Vector3d p = g.pts()[i].cast<double>();
      return std::abs(planes[r].head<3>().dot(p) + planes[r][3]) <=
             P.inlier_sigmas * P.sigma(range[i]);
    };
    queue.clear();
    for (int ci = 0; ci < g.CW * g.CH; ++ci) {
      const int r = cells[ci].region;
      if (r < 0 || !candidate[r]) continue;
      const int cx = ci % g.CW, cy = ci / g.CW;
      const int u1 = std::min(g.W, (cx + 1) * g.c), v1 = std::min(g.H, (cy + 1) * g.c);
      // Only the cell's border pixels go on the growth queue: an inside pixel's neighbours are the
      // cell's own, all decided here by the same test, so growing from it would change nothing.
      for (int v = cy * g.c; v < v1; ++v) {
        for (int u = cx * g.c; u < u1; ++u) {
          const size_t i = static_cast<size_t>(v) * g.W + u;
          if (!valid[i] || !near_plane(r, i)) continue;
          label[i] = r;
          if (u == cx * g.c || u == u1 - 1 || v == cy * g.c || v == v1 - 1)
            queue.push_back(static_cast<int32_t>(i));
        }
      }
    }
    grow_labels(g, P, near_plane);
  }

  template <class NearPlane>
  void grow_labels(const Grid& g, const SegmentationParams& P, const NearPlane& near_plane) {
    const auto continuous = [&](size_t a, size_t b) {
      const float ra = range[a];
      return std::abs(range[b] - ra) <= 0.02f * ra + 3.0f * static_cast<float>(P.sigma(ra));
    };
    for (size_t qi = 0; qi < queue.size(); ++qi) {
      const size_t i = static_cast<size_t>(queue[qi]);
      const int r = label[i];
      const int u = static_cast<int>(i % g.W), v = static_cast<int>(i / g.W);
      const int nb[4][2] = {{u - 1, v}, {u + 1, v}, {u, v - 1}, {u, v + 1}};
      for (const auto& q : nb) {
        if (q[0] < 0 || q[1] < 0 || q[0] >= g.W || q[1] >= g.H) continue;
        const size_t j = static_cast<size_t>(q[1]) * g.W + q[0];
        if (!valid[j] || label[j] >= 0 || !continuous(i, j) || !near_plane(r, j)) continue;
        label[j] = r;
        queue.push_back(static_cast<int32_t>(j));
      }
    }
  }

  // Refit every region on its pixels; merge adjacent coplanar regions, most shared pixels first.
  Merged merge_regions(const Grid& g, const SegmentationParams& P) {
    const int n_regions = static_cast<int>(regions.size());
    Merged mg;
    mg.pm.resize(n_regions);
    for (size_t i = 0; i < g.N; ++i) {
      if (label[i] >= 0) mg.pm[label[i]].add(g.pts()[i].cast<double>());
    }
    mg.parent.resize(n_regions);
    std::iota(mg.parent.begin(), mg.parent.end(), 0);
    mg.pf.resize(n_regions);
    for (int r = 0; r < n_regions; ++r) {
      if (mg.pm[r].n >= 3) mg.pf[r] = fit(mg.pm[r], false);
    }
    const double cos_merge = std::cos(P.merge_angle_deg * kDeg);
    for (const auto& pr : adjacent_pairs(g)) {
      if (-pr.first < 3) break;
      const int a = mg.root(static_cast<int>(pr.second >> 32)),
                b = mg.root(static_cast<int>(pr.second & 0xffffffffu));
      if (a == b || mg.pm[a].n < 3 || mg.pm[b].n < 3) continue;
      if (std::abs(mg.pf[a].normal.dot(mg.pf[b].normal)) < cos_merge) continue;
      Moments m = mg.pm[a];
      m.add(mg.pm[b]);
      const PlaneFit f = fit(m, false);
      const double limit = 1.3 * std::max(mg.pf[a].rms, mg.pf[b].rms) + P.noise_sigma_min_m;
      if (f.rms > limit) continue;
      mg.parent[b] = a;
      mg.pm[a] = m;
      mg.pf[a] = f;
    }
    for (size_t i = 0; i < g.N; ++i) {
      if (label[i] >= 0) label[i] = mg.root(label[i]);
    }
    return mg;
  }

  // Pairs of touching regions as (-shared pixel edges, (min << 32) | max), most shared first.
  std::vector<std::pair<int, uint64_t>> adjacent_pairs(const Grid& g) const {
    std::unordered_map<uint64_t, int> adjacency;
    for (int v = 0; v < g.H; ++v) {
      for (int u = 0; u < g.W; ++u) {
        const size_t i = static_cast<size_t>(v) * g.W + u;
        const int a = label[i];
        if (a < 0) continue;
        const int right = u + 1 < g.W ? label[i + 1] : -1;
        const int down = v + 1 < g.H ? label[i + g.W] : -1;
        for (int b : {right, down}) {
          if (b >= 0 && b != a)
            ++adjacency[(static_cast<uint64_t>(std::min(a, b)) << 32) | std::max(a, b)];
        }
      }
    }
    std::vector<std::pair<int, uint64_t>> pairs;
    for (const auto& kv : adjacency) pairs.emplace_back(-kv.second, kv.first);
    std::sort(pairs.begin(), pairs.end());
    return pairs;
  }

  // Accept planes (size filters, frame, hull, extent), biggest first; labels become primitive
  // indices.
  void accept_planes(const Grid& g, const SegmentationParams& P, const Eigen::Vector3d& up,
                     const Merged& mg, std::vector<Primitive>& out) {
    const int n_regions = static_cast<int>(regions.size());
    std::vector<int> prim_of_region(n_regions, -1);
    const auto boundary = boundaries(g, n_regions);
    std::vector<int> roots;
    for (int r = 0; r < n_regions; ++r) {
      if (mg.parent[r] == r && mg.pm[r].n >= P.min_plane_points) roots.push_back(r);
    }
    std::sort(roots.begin(), roots.end(), [&](int a, int b) { return mg.pm[a].n > mg.pm[b].n; });
    for (int r : roots) {
      const PlaneFit f = fit(mg.pm[r], true);
      Primitive prim;
      prim.type = PrimitiveType::plane;
      Eigen::Vector3d n = f.normal;
      if (n.dot(g.vp - f.centroid) < 0) n = -n;
      prim.normal_S = n;
      prim.offset_m = -n.dot(f.centroid);
      prim.centroid_S = f.centroid;
      prim.inliers = static_cast<int>(mg.pm[r].n);
      prim.rms_m = f.rms;
      PlanarOutline outline = planar_outline(boundary[r], f.centroid, n, f.axes.col(2));
      if (outline.area_m2 < P.min_plane_area_m2 || outline.extent_m.y() < P.min_plane_width_m)
        continue;
      set_outline(prim, std::move(outline));
      prim.gravity = classify_plane(n, up, P.orientation_tolerance_deg, &prim.angle_to_up_deg);
      prim_of_region[r] = static_cast<int>(out.size());
      out.push_back(std::move(prim));
    }
    for (size_t i = 0; i < g.N; ++i) {
      if (label[i] >= 0) label[i] = prim_of_region[label[i]];
    }
  }

  // Each region's boundary pixels (a pixel whose 4-neighbour is another label or the image edge).
  std::vector<std::vector<Eigen::Vector3d>> boundaries(const Grid& g, int n_regions) const {
    std::vector<std::vector<Eigen::Vector3d>> boundary(n_regions);
    for (int v = 0; v < g.H; ++v) {
      for (int u = 0; u < g.W; ++u) {
        const size_t i = static_cast<size_t>(v) * g.W + u;
        const int r = label[i];
        if (r < 0) continue;
        const bool edge = u == 0 || v == 0 || u == g.W - 1 || v == g.H - 1 || label[i - 1] != r ||
                          label[i + 1] != r || label[i - g.W] != r || label[i + g.W] != r;
        if (edge) boundary[r].push_back(g.pts()[i].cast<double>());
      }
    }
    return boundary;
  }

  // Cylinders in what the planes leave, and in narrow planes (the side of a post or a bottle is
  // flat within the noise across a few cells); such a plane is dropped when a cylinder takes most
  // of it.
  void add_cylinders(const Grid& g, const SegmentationParams& P, const Eigen::Vector3d& up,
                     std::vector<Primitive>& prims) {
    const int n_planes = static_cast<int>(prims.size());
    std::vector<bool> tentative(n_planes);
    for (int k = 0; k < n_planes; ++k) {
      // The widest strip of a cylinder of the largest radius that stays within the inlier band of
      // its tangent plane: chord 2 sqrt(2 r h) for sagitta h.
      const Primitive& pl = prims[k];
      const double h = P.inlier_sigmas * P.sigma((pl.centroid_S - g.vp).norm());
      tentative[k] = pl.extent_m.y() <= 2.0 * std::sqrt(2.0 * P.max_radius_m * h);
    }
    find_cylinders(*g.cloud, up, valid, range, label, prims, tentative, P, comp, queue);
    std::vector<int> kept_pixels(n_planes, 0);
    for (size_t i = 0; i < g.N; ++i) {
      if (label[i] >= 0 && label[i] < n_planes) ++kept_pixels[label[i]];
    }
    std::vector<int> new_index(prims.size(), -1);
    std::vector<Primitive> kept;
    for (int k = 0; k < static_cast<int>(prims.size()); ++k) {
      if (k < n_planes && tentative[k] && 2 * kept_pixels[k] < prims[k].inliers) continue;
      new_index[k] = static_cast<int>(kept.size());
      kept.push_back(std::move(prims[k]));
    }
    if (kept.size() != new_index.size()) {
      for (size_t i = 0; i < g.N; ++i) {
        if (label[i] >= 0) label[i] = new_index[label[i]];
      }
    }
    prims = std::move(kept);
  }
};

const char* to_string(PrimitiveType t) {
  return t == PrimitiveType::plane ? "plane" : "cylinder";
}
const char* to_string(GravityRelation g) {
  switch (g) {
    case GravityRelation::horizontal_up:
      return "horizontal_up";
    case GravityRelation::horizontal_down:
      return "horizontal_down";
    case GravityRelation::vertical:
      return "vertical";
    case GravityRelation::inclined:
      return "inclined";
  }
  return "?";
}

GravityRelation classify_plane(const Eigen::Vector3d& n, const Eigen::Vector3d& up, double tol,
                               double* angle) {
  const double a = std::acos(std::clamp(n.dot(up), -1.0, 1.0)) / kDeg;
  if (angle) *angle = a;
  if (a <= tol) return GravityRelation::horizontal_up;
  if (a >= 180.0 - tol) return GravityRelation::horizontal_down;
  if (std::abs(a - 90.0) <= tol) return GravityRelation::vertical;
  return GravityRelation::inclined;
}

GravityRelation classify_axis(const Eigen::Vector3d& axis, const Eigen::Vector3d& up, double tol,
                              double* angle) {
  const double a = std::acos(std::clamp(std::abs(axis.dot(up)), 0.0, 1.0)) / kDeg;
  if (angle) *angle = a;
  if (a <= tol) return GravityRelation::vertical;
  if (a >= 90.0 - tol) return GravityRelation::horizontal_up;
  return GravityRelation::inclined;
}

Segmenter::Segmenter(const SegmentationParams& params)
    : params_(params), scratch_(std::make_unique<Scratch>()) {
  if (params_.cell_px < 2) throw std::invalid_argument("segmentation: cell_px must be >= 2");
  if (!(params_.min_radius_m > 0) || !(params_.max_radius_m > params_.min_radius_m)) {
    throw std::invalid_argument("segmentation: need 0 < min_radius_m < max_radius_m");
  }
  if (!(params_.max_range_m > params_.min_range_m)) {
    throw std::invalid_argument("segmentation: need min_range_m < max_range_m");
  }
}
Segmenter::~Segmenter() = default;
Segmenter::Segmenter(Segmenter&&) noexcept = default;
Segmenter& Segmenter::operator=(Segmenter&&) noexcept = default;

SegmentationResult Segmenter::segment(const Cloud& input, const Eigen::Vector3d& up_in) {
  const auto t_start = Clock::now();
  check_input(input, up_in);
  const Eigen::Vector3d up = up_in.normalized();
  const SegmentationParams& P = params_;
  SegmentationResult res;
  res.input_points = static_cast<int>(input.points_S.size());
  // Unorganized input: make a range image first.
  Cloud organized_copy;
  const Cloud* cloud = &input;
  if (!input.organized()) {
    organized_copy = organize(input, P.voxel_m);
    cloud = &organized_copy;
  }
  const Grid g(*cloud, P.cell_px);
  Scratch& S = *scratch_;
  res.valid_points = S.mark_valid(g, P);
  if (!input.organized()) res.valid_points = std::min(res.valid_points, usable_points(input, P));
  res.width = cloud->width;
  res.height = cloud->height;
  if (res.valid_points == 0) {
    throw InputError(fmt::format("no valid point among {} (all NaN, (0, 0, 0) or outside {}-{} m)",
                                 res.input_points, P.min_range_m, P.max_range_m));
  }
  res.timing.prepare = ms_since(t_start);
  const auto timed = [](double& ms, auto&& stage) {
    const auto t0 = Clock::now();
    stage();
    ms = ms_since(t0);
  };
  timed(res.timing.cells, [&] { S.fit_cells(g, P); });
  timed(res.timing.grow, [&] { S.grow_regions(g, P); });
  Merged mg;
  timed(res.timing.refine, [&] {
    S.label_pixels(g, P);
    mg = S.merge_regions(g, P);
  });
  timed(res.timing.hulls, [&] { S.accept_planes(g, P, up, mg, res.primitives); });
  timed(res.timing.cylinders, [&] {
    if (P.cylinders) S.add_cylinders(g, P, up, res.primitives);
  });
  for (int k = 0; k < static_cast<int>(res.primitives.size()); ++k) res.primitives[k].id = k;
  res.labels = std::move(S.label);
  S.label.clear();
  res.timing.total = ms_since(t_start);
  return res;
}

}  // namespace afford::perception
