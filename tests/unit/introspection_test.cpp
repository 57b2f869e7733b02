// JSON introspection of generated types, the YAML printer of `afford topic echo`, and the registry.
#include <gtest/gtest.h>

#include <sstream>

#include <afford/core/json_introspection.hpp>
#include <afford/core/type_registry.hpp>
#include <afford/msg/sensors_traits.hpp>
#include <afford/msg/system_traits.hpp>

#include "yaml_print.hpp"

namespace {

TEST(Introspection, NestedStructInIdlOrder) {
  afford::msg::PoseStamped m;
  m.header().frame_id("world");
  m.header().seq(7);
  m.pose().position().z(1.25);
  m.pose().orientation().w(1.0);
  nlohmann::ordered_json j;
  afford::to_json_value(j, m, {});
  EXPECT_EQ(j["header"]["frame_id"], "world");
  EXPECT_EQ(j["header"]["seq"], 7);
  EXPECT_DOUBLE_EQ(j["pose"]["position"]["z"].get<double>(), 1.25);
  // Member order follows the IDL, not the alphabet.
  std::vector<std::string> keys;
  for (const auto& [k, v] : j.items()) keys.push_back(k);
  EXPECT_EQ(keys, (std::vector<std::string>{"header", "child_frame_id", "pose"}));
}

TEST(Introspection, LongSequencesAreCutAndSaySo) {
  afford::msg::PointCloud c;
  c.width(100);
  c.height(1);
  c.points().resize(300, 0.5f);
  nlohmann::ordered_json j;
  afford::to_json_value(j, c, afford::JsonOptions{16});
  EXPECT_EQ(j["points"]["size"], 300);
  EXPECT_EQ(j["points"]["head"].size(), 16u);
  EXPECT_TRUE(j["colors"].is_array());
  afford::to_json_value(j, c, afford::JsonOptions{0});
  EXPECT_EQ(j["points"].size(), 300u);
}

TEST(Introspection, EnumsByNameAndArrays) {
  afford::msg::ComponentStatus s;
  s.state(afford::msg::COMPONENT_ACTIVE);
  nlohmann::ordered_json j;
  afford::to_json_value(j, s, {});
  EXPECT_EQ(j["state"], "COMPONENT_ACTIVE");
  afford::msg::Imu imu;
  imu.orientation_covariance()[0] = -1;
  afford::to_json_value(j, imu, {});
  EXPECT_EQ(j["orientation_covariance"].size(), 9u);
  EXPECT_EQ(j["orientation_covariance"][0], -1.0);
}

TEST(Introspection, RegistryKnowsEveryStructAndRendersThroughTypeErasure) {
  afford::TypeRegistry r;
  afford::register_afford_msgs(r);
  for (const char* n :
       {"afford::msg::PointCloud", "afford::msg::Imu", "afford::msg::WrenchStamped",
        "afford::msg::ComponentStatus", "afford::msg::LogRecord", "afford::rpc::RequestHeader"}) {
    EXPECT_NE(r.find(n), nullptr) << n;
  }
  EXPECT_EQ(r.find("afford::msg::Nope"), nullptr);
  const auto* t = r.find("afford::msg::ComponentStatus");
  EXPECT_TRUE(t->keyed);
  EXPECT_FALSE(r.find("afford::msg::Pose")->keyed);
  afford::msg::ComponentStatus s;
  s.name("cam");
  nlohmann::ordered_json j;
  t->to_json(j, &s, {});
  EXPECT_EQ(j["name"], "cam");
}

TEST(YamlPrint, NestedAndCutSequences) {
  nlohmann::ordered_json j = {{"header", {{"frame_id", "world"}, {"seq", 3}}},
                              {"points", {{"size", 900}, {"head", {1.0, 2.0}}}},
                              {"empty", ""},
                              {"list", {{{"name", "a"}, {"v", 1}}}}};
  std::ostringstream out;
  afford::cli::print_yaml(out, j);
  const std::string s = out.str();
  EXPECT_NE(s.find("header:\n  frame_id: world\n  seq: 3\n"), std::string::npos) << s;
  EXPECT_NE(s.find("points: [1.0, 2.0]  # 900 elements, first 2 shown"), std::string::npos) << s;
  EXPECT_NE(s.find("empty: \"\"\n"), std::string::npos) << s;
  EXPECT_NE(s.find("list:\n- name: a\n  v: 1\n"), std::string::npos) << s;
}

}  // namespace
