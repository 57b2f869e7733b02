#pragma once
// The expression language of afford's SCXML datamodel ("afford", docs/statecharts.md): numbers,
// 'strings', true/false, data ids, _event.name and _event.data.<field>, In('state'), and
//   !x  -x  x*y x/y  x+y x-y  x<y x<=y x>y x>=y  x==y x!=y  x&&y  x||y  (C precedence,
//   parentheses).
// Parsed once when the statechart is loaded, evaluated against a Scope at run time.
#include <functional>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <variant>

namespace afford::statechart {

using Value = std::variant<double, bool, std::string>;
std::string to_string(const Value& v);
/// Truthiness as in ECMAScript for these types: 0, false and "" are false.
bool truthy(const Value& v);

/// A malformed expression (at parse time) or one that cannot be evaluated (unknown variable,
/// operands of the wrong type, division by zero).
class ExpressionError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// What an expression can see.
struct Scope {
  std::function<const Value*(const std::string& name)>
      lookup;  ///< data ids, "_event.name", "_event.data.x"
  std::function<bool(const std::string& state)> in_state;  ///< In('id')
};

class Expression {
 public:
  /// Throws ExpressionError naming the position of the fault.
  static Expression parse(const std::string& text);
  Value evaluate(const Scope& scope) const;
  const std::string& text() const { return text_; }

  struct Node;

 private:
  std::string text_;
  std::shared_ptr<const Node> root_;  // immutable, shared by copies
};

}  // namespace afford::statechart
