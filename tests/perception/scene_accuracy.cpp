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

namespace {

// Pixels of each ground-truth label: their count, centroid moments and image position.
struct LabelStats {
  int pixels = 0;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  Eigen::Matrix3d sq = Eigen::Matrix3d::Zero();
  Eigen::Vector2d uv = Eigen::Vector2d::Zero();  // sum of the pixel coordinates
  int interior = 0;  // pixels whose whole (2 r + 1)^2 neighbourhood has the label
};

std::map<int, LabelStats> label_stats(const sim::DepthFrame& frame, double min_image_width_px) {
  std::map<int, LabelStats> acc;
  for (size_t i = 0; i < frame.label.size(); ++i) {
    const int l = frame.label[i];
    if (l < 0) continue;
    auto& a = acc[l];
    ++a.pixels;
    const Eigen::Vector3d p = frame.points_C[i].cast<double>();
    a.sum += p;
    a.sq += p * p.transpose();
    a.uv +=
        Eigen::Vector2d(static_cast<double>(i % frame.width), static_cast<double>(i / frame.width));
  }
  // None for a sliver seen through a gap narrower than 2 r + 1 pixels.
  const int r = static_cast<int>(min_image_width_px / 2);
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
      acc[l].interior += all ? 1 : 0;
    }
  }
  return acc;
}

// The primitive holding most of a label's pixels, or -1.
int best_primitive(const std::map<int, int>& by_primitive) {
  int best = -1, count = 0;
  for (const auto& [prim, n] : by_primitive) {
    if (prim >= 0 && n > count) best = prim, count = n;
  }
  return best;
}

// The faces the criteria count as visible, from the frame's label statistics.
std::vector<VisibleFace> faces_of(const sim::Scene& scene, const std::string& camera,
                                  const sim::DepthFrame& frame,
                                  const std::map<int, LabelStats>& acc,
                                  const VisibleSurfaceCriteria& crit) {
  const Eigen::Isometry3d X_CW = scene.camera(camera).X_WC.inverse();
  std::vector<VisibleFace> faces;
  for (const auto& f : sim::planar_faces(scene)) {
    const int l = f.object * kFacesPerObject + f.face;
    const auto* vis = frame.visibility(f.object, f.face);
    const auto it = acc.find(l);
    if (!vis || it == acc.end()) continue;
    const LabelStats& a = it->second;
    const Eigen::Vector3d c = a.sum / a.pixels;
    // Visible width: a uniform strip of width w has variance w^2 / 12 across it.
    const Eigen::Matrix3d cov = a.sq / a.pixels - c * c.transpose();
    const Eigen::Vector3d ev = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(cov).eigenvalues();
    const double visible_width = std::sqrt(12.0 * std::max(0.0, ev[1]));
    const double image_width = a.interior > 0 ? crit.min_image_width_px : 0.0;
    if (vis->area_m2 < crit.min_plane_area_m2 ||
        std::min(f.size.minCoeff(), visible_width) < crit.min_plane_width_m ||
        image_width < crit.min_image_width_px || vis->pixels < crit.min_plane_pixels ||
        c.norm() > crit.max_range_m) {
      continue;
    }
    faces.push_back({f.name, l, X_CW.linear() * f.n_W, c, std::sqrt(12.0 * std::max(0.0, ev[2])),
                     vis->pixels, a.uv / a.pixels});
  }
  return faces;
}

}  // namespace

std::vector<VisibleFace> visible_planar_faces(const sim::Scene& scene, const std::string& camera,
                                              const sim::DepthFrame& frame,
                                              const VisibleSurfaceCriteria& crit) {
  return faces_of(scene, camera, frame, label_stats(frame, crit.min_image_width_px), crit);
}

FaceMatch match_face(const VisibleFace& face, const std::vector<PlaneFit>& planes,
                     double max_normal_deg, double max_offset_m) {
  FaceMatch best;
  for (size_t j = 0; j < planes.size(); ++j) {
    const PlaneFit& p = planes[j];
    // On the face: its centroid within the face's visible length of the face's centroid.
    if ((p.centroid - face.centroid_C).norm() > face.visible_length_m) continue;
    const double deg = std::acos(std::min(1.0, std::abs(face.n_C.dot(p.n)))) / kDeg;
    const double off = std::abs(p.n.dot(face.centroid_C) + p.d);
    const bool ok = deg <= max_normal_deg && off <= max_offset_m;
    // The best: one within tolerance first, then the nearest in angle.
    if (best.plane < 0 || (ok && !best.found) || (ok == best.found && deg < best.normal_deg)) {
      best = {static_cast<int>(j), ok, deg, off};
    }
  }
  return best;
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
  // Per ground-truth label: the primitives its pixels went to.
  std::map<int, std::map<int, int>> by_primitive;
  for (size_t i = 0; i < frame.label.size(); ++i) {
    if (frame.label[i] >= 0) ++by_primitive[frame.label[i]][rep.result.labels[i]];
  }
  const auto acc = label_stats(frame, crit.min_image_width_px);
  for (const auto& f : faces_of(scene, camera, frame, acc, crit)) {
    SurfaceCheck chk;
    chk.name = f.name;
    chk.range_m = f.centroid_C.norm();
    chk.pixels = f.pixels;
    chk.image_centre = f.image_centre;
    const int p = best_primitive(by_primitive[f.label]);
    chk.primitive = p;
    if (p < 0 || prims[p].type != perception::PrimitiveType::plane) {
      chk.why = p < 0 ? "no primitive on its pixels" : "its pixels went to a cylinder";
    } else {
      chk.normal_error_deg =
          std::acos(std::min(1.0, std::abs(f.n_C.dot(prims[p].normal_S)))) / kDeg;
      chk.offset_error_m = std::abs(prims[p].normal_S.dot(f.centroid_C) + prims[p].offset_m);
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
    const auto it = acc.find(l);
    if (!vis || it == acc.end()) continue;
    const Eigen::Vector3d c = it->second.sum / it->second.pixels;
    if (vis->pixels < crit.min_cylinder_pixels || c.norm() > crit.max_range_m) continue;
    SurfaceCheck chk;
    chk.name = cyl.name;
    chk.cylinder = true;
    chk.range_m = c.norm();
    chk.pixels = vis->pixels;
    const int p = best_primitive(by_primitive[l]);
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
