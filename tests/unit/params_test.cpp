#include <afford/core/params.hpp>

#include <gtest/gtest.h>

#include "test_support.hpp"

#include <cstdio>
#include <fstream>

namespace {

using afford::ParameterError;
using afford::Parameters;

std::string write_file(const std::string& text) {
  return afford::testing::write_temp_file(text, ".yaml");
}

template <class F>
void expect_error(F f, std::initializer_list<std::string> parts) {
  afford::testing::expect_throw_with<ParameterError>(f, parts);
}

TEST(Parameters, DefaultsFileAndOverrides) {
  const auto file =
      write_file("rate_hz: 20\ncamera:\n  width: 320\n  name: front\ngains: [1, 2.5]\n");
  auto p = Parameters::load(file, {"camera.width=640"});
  EXPECT_DOUBLE_EQ(p.declare<double>("rate_hz", 10, "rate"), 20);
  EXPECT_EQ(p.declare<int>("camera.width", 1, "w"), 640);
  EXPECT_EQ(p.declare<std::string>("camera.name", "x", "n"), "front");
  EXPECT_EQ(p.declare<std::vector<double>>("gains", {}, "g"), (std::vector<double>{1, 2.5}));
  EXPECT_TRUE(p.declare<bool>("enabled", true, "e"));
  EXPECT_NO_THROW(p.check_unknown());
  EXPECT_EQ(p.get<int>("camera.width"), 640);
  ASSERT_EQ(p.effective().size(), 5u);
  EXPECT_FALSE(p.effective()[0].from_default);
  EXPECT_TRUE(p.effective()[4].from_default);
  std::remove(file.c_str());
}

TEST(Parameters, UnknownKeyNamesKeyAndLine) {
  const auto file = write_file("rate_hz: 20\nrtae_hz: 5\n");
  auto p = Parameters::load(file, {});
  p.declare<double>("rate_hz", 10, "rate");
  expect_error([&] { p.check_unknown(); }, {"rtae_hz", file + ":2", "rate_hz"});
  std::remove(file.c_str());
}

TEST(Parameters, WrongTypeNamesOrigin) {
  auto p = Parameters::load("", {"rate_hz=fast", "n=1.5", "list=3"});
  expect_error([&] { p.declare<double>("rate_hz", 10, ""); },
               {"rate_hz", "--set", "expected double", "fast"});
  expect_error([&] { p.declare<int>("n", 1, ""); }, {"'n'", "expected int"});
  expect_error([&] { p.declare<std::vector<double>>("list", {}, ""); }, {"expected a list"});
}

TEST(Parameters, RangeOneOfAndNonFinite) {
  auto p = Parameters::load("", {"rate=-1", "mode=fast", "x=.nan", "y=.inf"});
  expect_error([&] { p.declare<double>("rate", 1, "", {.min = 0}); }, {"below the minimum 0"});
  expect_error(
      [&] {
        p.declare<std::string>("mode", "slow", "", {.one_of = {"slow", "medium"}});
      },
      {"not one of [slow, medium]"});
  expect_error([&] { p.declare<double>("x", 0, ""); }, {"finite"});
  expect_error([&] { p.declare<double>("y", 0, ""); }, {"finite"});
}

TEST(Parameters, DefaultsAndChecksInWordsAndUncheckedForHelp) {
  // What a component's --help lists: each parameter's default and its checks in words.
  auto p = Parameters::load("", {"rate=5"});
  EXPECT_EQ(p.declare<double>("rate", 1, "Hz", {.min = 0.01, .max = 30}), 5.0);
  p.declare<std::string>("mode", "slow", "", {.one_of = {"slow", "fast"}});
  p.declare<std::vector<double>>("point", {0, 0, 0}, "", {.sizes = {3}});
  p.declare<int>("n", 2, "");
  const auto& e = p.effective();
  ASSERT_EQ(e.size(), 4u);
  EXPECT_EQ(e[0].value, "5");
  EXPECT_EQ(e[0].default_value, "1");
  EXPECT_EQ(e[0].range, "[0.01, 30]");
  EXPECT_EQ(e[1].range, "one of: slow, fast");
  EXPECT_EQ(e[2].range, "3 elements");
  EXPECT_EQ(e[3].range, "");
  // A required parameter: its default fails its own check. Unchecked, it is listed all the same.
  auto help = Parameters::load("", {});
  help.set_unchecked(true);
  help.declare<std::string>("scene", "", "scene file", {.custom = [](const std::string& s) {
                              return s.empty() ? std::string("is required") : std::string();
                            }});
  ASSERT_EQ(help.effective().size(), 1u);
  EXPECT_EQ(help.effective()[0].range, "checked");
  auto strict = Parameters::load("", {});
  expect_error([&] { strict.declare<double>("rate", -1, "", {.min = 0}); }, {"below the minimum"});
  EXPECT_TRUE(strict.effective().empty()) << "a refused parameter is not listed as effective";
}

TEST(Parameters, ListSizes) {
  auto p = Parameters::load("", {"point=[1, 2]", "maybe=[]", "ok=[1, 2, 3]"});
  expect_error([&] { p.declare<std::vector<double>>("point", {}, "", {.sizes = {3}}); },
               {"'point'", "has 2 elements, expected 3"});
  EXPECT_TRUE(p.declare<std::vector<double>>("maybe", {1, 2, 3}, "", {.sizes = {0, 3}}).empty());
  EXPECT_EQ(p.declare<std::vector<double>>("ok", {}, "", {.sizes = {0, 3}}).size(), 3u);
}

TEST(Parameters, MalformedInput) {
  const auto bad = write_file("a: [1, 2\nb: 3\n");
  expect_error([&] { Parameters::load(bad, {}); }, {bad, "malformed YAML"});
  const auto list = write_file("- 1\n- 2\n");
  expect_error([&] { Parameters::load(list, {}); }, {"map of parameters"});
  const auto dup = write_file("a: 1\na: 2\n");
  expect_error([&] { Parameters::load(dup, {}); }, {"given twice"});
  expect_error([&] { Parameters::load("/nonexistent/p.yaml", {}); },
               {"cannot read", "/nonexistent/p.yaml"});
  expect_error([&] { Parameters::load("", {"novalue"}); }, {"key=value"});
  for (const auto& f : {bad, list, dup}) std::remove(f.c_str());
}

TEST(Parameters, DeclareTwiceAndUndeclaredGet) {
  auto p = Parameters::load("", {});
  p.declare<int>("a", 1, "");
  expect_error([&] { p.declare<int>("a", 2, ""); }, {"declared twice"});
  expect_error([&] { p.get<int>("b"); }, {"not declared"});
  expect_error([&] { p.get<double>("a"); }, {"is a int"});
}

// `afford param set`: a runtime parameter changes, checked as at start, and its on_change sees the
// new value; a refused value, a parameter fixed at start and an unknown one change nothing and say
// why; on_change may refuse a value too.
TEST(Parameters, RuntimeChangesAreCheckedAndReachTheComponent) {
  auto p = Parameters::load("", {"rate_hz=2"});
  std::vector<double> seen;
  EXPECT_EQ(p.declare_runtime<double>("rate_hz", 10, "Hz", {.min = 0.01, .max = 1000},
                                      [&](const double& v) { seen.push_back(v); }),
            2.0);
  p.declare<int>("width", 640, "px");
  p.declare_runtime<int>("odd", 1, "", {}, [](const int& v) {
    if (v % 2 == 0) throw ParameterError("odd must be odd");
  });
  const auto info = p.set("rate_hz", "20");
  EXPECT_EQ(info.value, "20");
  EXPECT_TRUE(info.runtime);
  EXPECT_EQ(seen, std::vector<double>{20.0});
  EXPECT_EQ(p.get<double>("rate_hz"), 20.0);
  EXPECT_EQ(p.effective()[0].value, "20");
  EXPECT_FALSE(p.effective()[1].runtime);

  expect_error([&] { p.set("rate_hz", "5000"); }, {"'rate_hz'", "above the maximum 1000"});
  expect_error([&] { p.set("rate_hz", "fast"); }, {"'rate_hz'", "expected double"});
  expect_error([&] { p.set("rate_hz", "[1"); }, {"'rate_hz'", "not valid YAML"});
  expect_error([&] { p.set("width", "320"); },
               {"'width' is fixed at start", "--set width=", "run time: rate_hz, odd"});
  expect_error([&] { p.set("nosuch", "1"); }, {"no parameter 'nosuch'", "rate_hz, width, odd"});
  expect_error([&] { p.set("odd", "4"); }, {"odd must be odd"});
  EXPECT_EQ(seen, std::vector<double>{20.0}) << "refused values never reach on_change";
  EXPECT_EQ(p.get<double>("rate_hz"), 20.0);
  EXPECT_EQ(p.get<int>("odd"), 1);
  EXPECT_EQ(p.set("odd", "3").value, "3");
}

}  // namespace
