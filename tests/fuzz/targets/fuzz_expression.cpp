// libFuzzer target (issue 25): the SCXML expression language (the parser's length and depth
// bounds, the evaluator). Parsed and evaluated with one variable known; refused with
// ExpressionError; anything else is a finding.
#include <cstddef>
#include <cstdint>
#include <string>

#include <afford/statechart/expression.hpp>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  namespace sc = afford::statechart;
  const std::string text(reinterpret_cast<const char*>(data), size);
  const sc::Value x = 2.5;
  sc::Scope scope;
  scope.lookup = [&](const std::string& name) { return name == "x" ? &x : nullptr; };
  scope.in_state = [](const std::string& state) { return state == "idle"; };
  try {
    (void)sc::Expression::parse(text).evaluate(scope);
  } catch (const sc::ExpressionError&) {
  }
  return 0;
}
