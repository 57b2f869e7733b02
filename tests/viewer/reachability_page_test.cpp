// A reachability map on demand in the page: the best quality of each reached position cell at its
// centre, and no file but those on offer.
#include <afford/viewer/reachability_page.hpp>

#include <unistd.h>

#include <cstdio>
#include <filesystem>

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <afford/reachability/generator.hpp>

namespace {

namespace reach = afford::reachability;

// Two orientations of one position (0.2 and 0.8) and one cell of another (0.5).
reach::ReachabilityMap three_cells() {
  reach::MapHeader h;
  h.robot_name = "armar4_like";
  h.end_effector = "right_hand";
  h.grid = reach::coarse_options("right_hand").grid;
  reach::ReachabilityMap m(h);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(0.5, -0.2, 0.9);
  m.raise(static_cast<uint64_t>(m.grid().index(X)), reach::ReachabilityMap::quantize(0.2));
  X.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY()).toRotationMatrix();
  m.raise(static_cast<uint64_t>(m.grid().index(X)), reach::ReachabilityMap::quantize(0.8));
  X.translation() = Eigen::Vector3d(0.3, -0.2, 0.9);
  m.raise(static_cast<uint64_t>(m.grid().index(X)), reach::ReachabilityMap::quantize(0.5));
  return m;
}

TEST(ReachabilityPage, TheBestOfEachReachedPositionAtItsCentre) {
  const auto m = three_cells();
  const auto j = nlohmann::json::parse(afford::viewer::reachability_points_json(m, "m.afrm"));
  ASSERT_EQ(j["quality"].size(), 2u);
  ASSERT_EQ(j["points"].size(), 6u);
  ASSERT_EQ(j["rgb"].size(), 6u);
  EXPECT_EQ(j["frame"], "stance");
  std::vector<double> q = j["quality"];
  std::sort(q.begin(), q.end());
  EXPECT_NEAR(q[0], 0.5, 1.0 / 255);
  EXPECT_NEAR(q[1], 0.8, 1.0 / 255) << "the best of the position's two orientations";
}

TEST(ReachabilityPage, OnlyTheFilesOnOffer) {
  const std::string f = (std::filesystem::temp_directory_path() /
                         ("afford-viewer-map-" + std::to_string(::getpid()) + ".afrm"))
                            .string();
  three_cells().save(f);
  afford::viewer::ReachabilityPages pages({f});
  const auto list = nlohmann::json::parse(pages.page("/reachability/maps.json", "")->body);
  ASSERT_EQ(list.size(), 1u);
  EXPECT_EQ(list[0]["end_effector"], "right_hand");
  // The path percent-encoded, as the page's encodeURIComponent writes it.
  std::string encoded;
  for (const char c : f) encoded += c == '/' ? std::string("%2F") : std::string(1, c);
  const auto points = pages.page("/reachability/points.json", "file=" + encoded);
  ASSERT_TRUE(points);
  EXPECT_EQ(nlohmann::json::parse(points->body)["quality"].size(), 2u);
  EXPECT_THROW(pages.page("/reachability/points.json", "file=%2Fetc%2Fpasswd"),
               std::invalid_argument);
  EXPECT_THROW(pages.page("/reachability/points.json", "file=%zz"), std::invalid_argument);
  EXPECT_FALSE(pages.page("/other", ""));
  std::filesystem::remove(f);
}

}  // namespace
