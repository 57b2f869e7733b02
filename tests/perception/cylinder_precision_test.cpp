// Cylinder precision and recall on the labelled real scans (the mOSD files carry a ground-truth
// label per point: 0 invalid, 1-2 the table, >= 20 one object each), and the mug scene's single
// cylinder. A false cylinder becomes a grasp hypothesis on thin air, so precision is held at 1.
//
// How each object's shape was decided: by a person, from the scan's own colour image with the
// labelled pixels drawn over it (tests/data/README.md): cans, tubes, tins and mugs are cylinders;
// boxes and books are planar. Nothing here comes from afford's own fits.
//
// A reported cylinder is a true positive when most of its inlier pixels carry the label of one
// cylindrical object; on the table, on a planar object or on unlabelled pixels it is false.
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>

#include <afford/perception/gravity.hpp>
#include <afford/perception/io.hpp>
#include <afford/perception/segmentation.hpp>

#include "real_scans.hpp"
#include "test_support.hpp"

namespace {

namespace per = afford::perception;

enum class Shape { table, planar, cylinder };

struct Object {
  std::vector<uint32_t> labels;  // a mug's outside and its inside are two labels of one object
  Shape shape;
  const char* what;
};

// What the test holds each scan to: the false cylinders at most, the cylindrical objects found at
// least.
struct Expected {
  int max_false, min_found;
};

struct LabelledScan {
  const char* file;
  std::vector<Object> objects;
  Expected expected;
};

const std::vector<LabelledScan>& labelled_scans() {
  static const std::vector<LabelledScan> scans = {
      {"mOSD_test33.pcd",
       {{{1}, Shape::table, "table"},
        {{20}, Shape::cylinder, "round biscuit tin, standing"},
        {{30}, Shape::cylinder, "Pringles can, standing"},
        {{40}, Shape::cylinder, "small round container on the tin"},
        {{50, 51}, Shape::cylinder, "mug (outside, inside)"}},
       {0, 3}},
      {"mOSD_test50.pcd",
       {{{1, 2}, Shape::table, "table (and the part seen under the can)"},
        {{20}, Shape::planar, "book"},
        {{30}, Shape::planar, "small box, standing"},
        {{40}, Shape::cylinder, "pill tube, standing"},
        {{50}, Shape::planar, "grey block"},
        {{60}, Shape::planar, "cereal box, left"},
        {{70}, Shape::planar, "cereal box, behind"},
        {{80}, Shape::cylinder, "Pringles can, lying across the boxes"}},
       {0, 2}}};
  return scans;
}

// The object a label belongs to, or nullptr (0: no valid point; an unlisted label).
const Object* object_of(const LabelledScan& s, uint32_t label) {
  for (const auto& o : s.objects) {
    for (uint32_t l : o.labels) {
      if (l == label) return &o;
    }
  }
  return nullptr;
}

struct Score {
  int true_positives = 0, false_positives = 0, cylinders_found = 0, cylinders_total = 0;
  std::string report;
};

// Segments the scan and scores its cylinders against the labels; nullopt without the test data.
std::optional<Score> score(const LabelledScan& s, const per::SegmentationParams& params = {}) {
  const auto path = afford::testing::test_data(std::string("pointclouds/") + s.file);
  if (!path) return std::nullopt;
  pcl::PointCloud<pcl::PointXYZL> labelled;
  if (pcl::io::loadPCDFile(*path, labelled) != 0) ADD_FAILURE() << "cannot read " << *path;
  const per::Cloud cloud = per::load_cloud(*path);
  EXPECT_EQ(labelled.size(), cloud.size());
  const per::SegmentationResult r =
      per::Segmenter(params).segment(cloud, afford::testing::real_scan_up(s.file).normalized());
  // Per primitive: its inlier pixels by ground-truth object.
  std::map<int, std::map<const Object*, int>> pixels;
  for (size_t i = 0; i < r.labels.size() && i < labelled.size(); ++i) {
    if (r.labels[i] >= 0) ++pixels[r.labels[i]][object_of(s, labelled[i].label)];
  }
  Score sc;
  std::map<const Object*, bool> found;
  for (const auto& p : r.primitives) {
    if (p.type != per::PrimitiveType::cylinder) continue;
    const Object* best = nullptr;
    int best_n = 0, all = 0;
    for (const auto& [o, n] : pixels[p.id]) {
      all += n;
      if (n > best_n) best = o, best_n = n;
    }
    const bool tp = best && best->shape == Shape::cylinder && 2 * best_n > all;
    (tp ? sc.true_positives : sc.false_positives)++;
    if (tp) found[best] = true;
    sc.report += fmt::format("  cylinder #{} r {:.3f} m, {} inliers: {} of them on {} -> {}\n",
                             p.id, p.radius_m, all, best_n, best ? best->what : "no object",
                             tp ? "true" : "FALSE");
  }
  for (const auto& o : s.objects) {
    if (o.shape != Shape::cylinder) continue;
    ++sc.cylinders_total;
    sc.cylinders_found += found[&o] ? 1 : 0;
    if (!found[&o]) sc.report += fmt::format("  missed: {}\n", o.what);
  }
  return sc;
}

TEST(CylinderPrecision, PrecisionAndRecallOnTheLabelledScans) {
  for (const auto& s : labelled_scans()) {
    const auto sc = score(s);
    if (!sc) GTEST_SKIP() << "no test data";
    const int reported = sc->true_positives + sc->false_positives;
    const double precision =
        reported ? static_cast<double>(sc->true_positives) / static_cast<double>(reported) : 1.0;
    const double recall =
        static_cast<double>(sc->cylinders_found) / static_cast<double>(sc->cylinders_total);
    std::printf("%s: precision %.2f (%d of %d), recall %.2f (%d of %d objects)\n%s", s.file,
                precision, sc->true_positives, reported, recall, sc->cylinders_found,
                sc->cylinders_total, sc->report.c_str());
    // Measured with min_fold_rms_ratio 1 (the default): test33 3 of 3 true (was 2 of 2), test50 2
    // of 2 (was 2 of 7: four cylinders on box edges, one on the corner of the cereal box behind).
    const Expected& e = s.expected;
    EXPECT_LE(sc->false_positives, e.max_false) << s.file << "\n" << sc->report;
    EXPECT_GE(sc->cylinders_found, e.min_found) << s.file << "\n" << sc->report;
  }
}

// min_fold_rms_ratio trades precision for recall: the sweep docs/perception.md shows.
TEST(CylinderPrecision, TheFoldRatioTradesPrecisionForRecall) {
  std::printf("| min_fold_rms_ratio | file | precision | recall |\n| --- | --- | --- | --- |\n");
  for (const double ratio : {0.0, 0.8, 1.0, 1.2, 1.5}) {
    per::SegmentationParams params;
    params.min_fold_rms_ratio = ratio;
    for (const auto& s : labelled_scans()) {
      const auto sc = score(s, params);
      if (!sc) GTEST_SKIP() << "no test data";
      const int reported = sc->true_positives + sc->false_positives;
      std::printf("| %.1f | %s | %d of %d | %d of %d |\n", ratio, s.file, sc->true_positives,
                  reported, sc->cylinders_found, sc->cylinders_total);
    }
  }
}

// The mug scene (one mug on a table) gives the mug and only it: standing, its radius, and no
// cylinder on the table top; with the README's up and with the up `--gravity auto` estimates (0.1
// deg apart, which is enough to change what RANSAC finds). Before the parts of one object were
// merged it gave 5: the mug's front (flattened by the stereo matching: r 0.079 m, tilted 15 deg),
// both sides together, its inside, its handle, and one 2.2 m away in the clutter behind (r 0.013 m,
// 1.6 noise sigmas, 0.1 m long).
void expect_the_mug_alone(const per::Cloud& cloud, const Eigen::Vector3d& up, const char* which) {
  const auto r = per::Segmenter().segment(cloud, up.normalized());
  ASSERT_FALSE(r.primitives.empty());
  const per::Primitive& table = r.primitives[0];  // the largest plane
  ASSERT_EQ(table.type, per::PrimitiveType::plane);
  std::string report;
  int cylinders = 0, mugs = 0, on_table = 0;
  for (const auto& p : r.primitives) {
    if (p.type != per::PrimitiveType::cylinder) continue;
    ++cylinders;
    report += fmt::format("  #{} r {:.3f} m at ({:.2f}, {:.2f}, {:.2f}), {:.0f} deg to up\n", p.id,
                          p.radius_m, p.centroid_S.x(), p.centroid_S.y(), p.centroid_S.z(),
                          p.angle_to_up_deg);
    // The mug: a mug is 6-10 cm across; this one stands 0.75 m from the camera.
    mugs += p.radius_m > 0.03 && p.radius_m < 0.05 && p.angle_to_up_deg < 10.0 &&
            p.centroid_S.norm() < 1.0;
    // Lying in the table top: its axis within the table's noise band, nearly parallel to it.
    const double height_m = table.normal_S.dot(p.axis_point_S) + table.offset_m;
    on_table += std::abs(height_m) < 0.01 && std::abs(table.normal_S.dot(p.axis_S)) < 0.2;
  }
  std::printf("mug scene cylinders, %s:\n%s", which, report.c_str());
  EXPECT_EQ(cylinders, 1) << which << "\n" << report;
  EXPECT_EQ(mugs, 1) << which << "\n" << report;
  EXPECT_EQ(on_table, 0) << which << "\n" << report;
}

TEST(CylinderPrecision, TheMugSceneGivesTheMugAndOnlyIt) {
  const char* file = "table_scene_mug_stereo_textured.pcd";
  const auto path = afford::testing::test_data(std::string("pointclouds/") + file);
  if (!path) GTEST_SKIP() << "no test data";
  const per::Cloud cloud = per::load_cloud(*path);
  expect_the_mug_alone(cloud, afford::testing::real_scan_up(file), "the README's up");
  expect_the_mug_alone(cloud, per::estimate_up(cloud).up_S, "the estimated up");
}

}  // namespace
