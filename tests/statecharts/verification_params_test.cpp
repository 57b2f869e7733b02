// statecharts/verification/verification.yaml documents afford-verify's defaults: it must state
// exactly the verification chart's <data> defaults and afford::verification::Params' defaults, so
// that a change to either cannot leave the documented file behind.
#include <map>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <afford/statechart/statechart.hpp>
#include <afford/verification/verifier.hpp>

namespace {

namespace sc = afford::statechart;
const std::string kDir = std::string(AFFORD_STATECHARTS_DIR) + "/verification/";

TEST(VerificationParameters, TheFileStatesTheChartsDataDefaults) {
  const auto chart = sc::Statechart::load(kDir + "verification.scxml");
  const YAML::Node file = YAML::LoadFile(kDir + "verification.yaml");
  std::map<std::string, double> listed;
  for (const auto& item : file["data"]) {
    const auto text = item.as<std::string>();
    const auto eq = text.find('=');
    ASSERT_NE(eq, std::string::npos) << text;
    listed[text.substr(0, eq)] = std::stod(text.substr(eq + 1));
  }
  const sc::Scope no_names{[](const std::string&) -> const sc::Value* { return nullptr; }, {}};
  size_t numeric = 0;
  for (const auto& [id, expr] : chart->data()) {
    if (!expr) continue;
    const sc::Value v = expr->evaluate(no_names);
    // The chart's state (hypothesis, decision...) starts as text: only numbers are parameters.
    if (!std::holds_alternative<double>(v)) continue;
    if (id == "peak_n" || id == "displacement_m") continue;  // measured, not parameters
    ++numeric;
    ASSERT_TRUE(listed.count(id)) << "verification.yaml lacks the chart's " << id;
    EXPECT_DOUBLE_EQ(listed[id], std::get<double>(v)) << id;
    listed.erase(id);
  }
  EXPECT_GE(numeric, 13u);
  for (const auto& [id, v] : listed)
    ADD_FAILURE() << "verification.yaml names " << id << ", not a chart <data>";
}

TEST(VerificationParameters, TheFileStatesTheHostsDefaults) {
  const YAML::Node file = YAML::LoadFile(kDir + "verification.yaml");
  const afford::verification::Params p;
  const std::map<std::string, double> defaults{
      {"admittance", p.admittance_mps_per_n}, {"push_speed_max", p.push_speed_max_mps},
      {"retract_speed", p.retract_speed_mps}, {"command_horizon_s", p.command_horizon_s},
      {"wrench_timeout", p.wrench_timeout_s}, {"edge_margin", p.edge_margin_m},
      {"via_offset", p.via_offset_m},         {"joint_speed", p.joint_speed_radps},
      {"ik_time_budget", p.ik_time_budget_s},
  };
  for (const auto& [key, value] : defaults) {
    ASSERT_TRUE(file[key]) << "verification.yaml lacks " << key;
    EXPECT_DOUBLE_EQ(file[key].as<double>(), value) << key;
  }
}

}  // namespace
