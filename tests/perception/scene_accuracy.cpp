#include "scene_accuracy.hpp"

#include <cmath>
#include <map>
#include <numbers>

#include <fmt/format.h>
#include <Eigen/Eigenvalues>

#include <afford/perception/sim_view.hpp>
#include <afford/sim/raycast.hpp>

namespace afford::test {

namespace {
constexpr int kFacesPerObject = 8;  // as in sim::DepthFrame::label
constexpr double kDeg = std::numbers::pi / 180.0;
}  // namespace

perception::Cloud render_cloud(const sim::Scene& scene, const std::string& camera, uint64_t seed,
                               sim::DepthFrame* frame_out) {
  const sim::RayCaster caster(scene);
  const sim::Camera cam;
  sim::DepthFrame f = cam.render(caster, scene.camera(camera).X_WC, seed);
  perception::Cloud c = perception::to_cloud(f);
  if (frame_out) *frame_out = std::move(f);
  return c;
}

Eigen::Vector3d up_in_camera(const sim::Scene& scene, const std::string& camera) {
  return perception::up_in_camera(scene, scene.camera(camera).X_WC);
}

ViewReport check_view(const sim::Scene& scene, const std::string& camera,
                      const perception::SegmentationParams& sp, const VisibleSurfaceCriteria& crit,
                      uint64_t seed, double max_normal_deg, double max_offset_m,
                      double max_radius_m, double max_axis_deg) {
  sim::DepthFrame frame;
  const perception::Cloud cloud = render_cloud(scene, camera, seed, &frame);
  perception::Segmenter seg(sp);
  ViewReport rep;
  rep.result = seg.segment(cloud, up_in_camera(scene, camera));
  const auto& prims = rep.result.primitives;
  const Eigen::Isometry3d X_CW = scene.camera(camera).X_WC.inverse();

  // Pixels of each label: their centroid and range, and which primitive holds most of them.
  struct Acc {
    int pixels = 0;
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    Eigen::Matrix3d sq = Eigen::Matrix3d::Zero();
    Eigen::Vector3d uv = Eigen::Vector3d::Zero();    // sums of u, v, 1 ...
    Eigen::Matrix3d uvsq = Eigen::Matrix3d::Zero();  // ... and their products
    std::map<int, int> by_primitive;
  };
  std::map<int, Acc> acc;
  for (size_t i = 0; i < frame.label.size(); ++i) {
    const int l = frame.label[i];
    if (l < 0) continue;
    auto& a = acc[l];
    ++a.pixels;
    const Eigen::Vector3d p = frame.points_C[i].cast<double>();
    a.sum += p;
    a.sq += p * p.transpose();
    const Eigen::Vector3d px(static_cast<double>(i % frame.width),
                             static_cast<double>(i / frame.width), 1.0);
    a.uv += px;
    a.uvsq += px * px.transpose();
    ++a.by_primitive[rep.result.labels[i]];
  }
  // Pixels of a label whose whole (2 r + 1)^2 neighbourhood has that label: none for a sliver seen
  // through a gap narrower than 2 r + 1 pixels.
  std::map<int, int> interior;
  {
    const int r = static_cast<int>(crit.min_image_width_px / 2);
    for (int v = r; v < frame.height - r; ++v) {
      for (int u = r; u < frame.width - r; ++u) {
        const int l = frame.label[static_cast<size_t>(v) * frame.width + u];
        if (l < 0) continue;
        bool all = true;
        for (int dv = -r; dv <= r && all; dv += r) {
          for (int du = -r; du <= r && all; du += r) {
            all = frame.label[static_cast<size_t>(v + dv) * frame.width + (u + du)] == l;
          }
        }
        interior[l] += all ? 1 : 0;
      }
    }
  }
  const auto image_width = [&](int l) { return interior[l] > 0 ? crit.min_image_width_px : 0.0; };
  const auto best_primitive = [&](const Acc& a) {
    int best = -1, count = 0;
    for (const auto& kv : a.by_primitive) {
      if (kv.first >= 0 && kv.second > count) {
        best = kv.first;
        count = kv.second;
      }
    }
    return best;
  };
  for (const auto& f : sim::planar_faces(scene)) {
    const int l = f.object * kFacesPerObject + f.face;
    const auto* vis = frame.visibility(f.object, f.face);
    if (!vis || !acc.count(l)) continue;
    const Acc& a = acc[l];
    const Eigen::Vector3d c = a.sum / a.pixels;
    // Visible width: a uniform strip of width w has variance w^2 / 12 across it.
    const Eigen::Matrix3d cov = a.sq / a.pixels - c * c.transpose();
    const double visible_width = std::sqrt(
        12.0 * std::max(0.0, Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(cov).eigenvalues()[1]));
    if (vis->area_m2 < crit.min_plane_area_m2 ||
        std::min(f.size.minCoeff(), visible_width) < crit.min_plane_width_m ||
        image_width(l) < crit.min_image_width_px || vis->pixels < crit.min_plane_pixels ||
        c.norm() > crit.max_range_m) {
      continue;
    }
    SurfaceCheck chk;
    chk.name = f.name;
    chk.range_m = c.norm();
    chk.pixels = vis->pixels;
    chk.image_centre = a.uv.head<2>() / a.pixels;
    const int p = best_primitive(a);
    chk.primitive = p;
    if (p < 0 || prims[p].type != perception::PrimitiveType::plane) {
      chk.why = p < 0 ? "no primitive on its pixels" : "its pixels went to a cylinder";
    } else {
      const Eigen::Vector3d n_C = X_CW.linear() * f.n_W;
      chk.normal_error_deg = std::acos(std::min(1.0, std::abs(n_C.dot(prims[p].normal_S)))) / kDeg;
      chk.offset_error_m = std::abs(prims[p].normal_S.dot(c) + prims[p].offset_m);
      // Centroid of noisy points: its own noise is sigma / sqrt(pixels), far below the tolerance.
      chk.found = chk.normal_error_deg <= max_normal_deg && chk.offset_error_m <= max_offset_m;
      if (!chk.found) chk.why = "outside tolerance";
    }
    rep.found += chk.found;
    rep.checks.push_back(chk);
  }
  for (const auto& cyl : sim::cylinder_surfaces(scene)) {
    const int l = cyl.object * kFacesPerObject + 0;
    const auto* vis = frame.visibility(cyl.object, 0);
    if (!vis || !acc.count(l)) continue;
    const Acc& a = acc[l];
    const Eigen::Vector3d c = a.sum / a.pixels;
    if (vis->pixels < crit.min_cylinder_pixels || c.norm() > crit.max_range_m) continue;
    SurfaceCheck chk;
    chk.name = cyl.name;
    chk.cylinder = true;
    chk.range_m = c.norm();
    chk.pixels = vis->pixels;
    const int p = best_primitive(a);
    chk.primitive = p;
    if (p < 0 || prims[p].type != perception::PrimitiveType::cylinder) {
      chk.why = p < 0 ? "no primitive on its pixels" : "its pixels went to a plane";
    } else {
      const Eigen::Vector3d axis_C = X_CW.linear() * cyl.axis_W;
      const Eigen::Vector3d p_C = X_CW * cyl.p_W;
      chk.normal_error_deg = std::acos(std::min(1.0, std::abs(axis_C.dot(prims[p].axis_S)))) / kDeg;
      chk.radius_error_m = std::abs(prims[p].radius_m - cyl.radius);
      chk.radius_signed_m = prims[p].radius_m - cyl.radius;
      Eigen::Vector3d v = prims[p].axis_point_S - p_C;
      chk.axis_distance_m = (v - v.dot(axis_C) * axis_C).norm();
      chk.found = chk.normal_error_deg <= max_axis_deg && chk.radius_error_m <= max_radius_m;
      if (!chk.found) chk.why = "outside tolerance";
    }
    rep.found += chk.found;
    rep.checks.push_back(chk);
  }
  return rep;
}

}  // namespace afford::test
