#include <afford/statechart/expression.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <vector>

#include <fmt/format.h>

namespace afford::statechart {

std::string to_string(const Value& v) {
  if (const auto* d = std::get_if<double>(&v)) {
    if (std::isfinite(*d) && *d == std::floor(*d) && std::abs(*d) < 1e15)
      return fmt::format("{}", static_cast<long long>(*d));
    return fmt::format("{}", *d);
  }
  if (const auto* b = std::get_if<bool>(&v)) return *b ? "true" : "false";
  return std::get<std::string>(v);
}

bool truthy(const Value& v) {
  if (const auto* d = std::get_if<double>(&v)) return *d != 0 && !std::isnan(*d);
  if (const auto* b = std::get_if<bool>(&v)) return *b;
  return !std::get<std::string>(v).empty();
}

struct Expression::Node {
  enum class Kind { literal, variable, unary, binary, in_state } kind;
  Value value;       // literal
  std::string name;  // variable, in_state; operator of unary/binary
  std::shared_ptr<const Node> a, b;
  int depth = 1;  // of the tree below (evaluation and destruction recurse this deep)
};

namespace {

// Bounds on an expression (issue 25): parsing, evaluating and freeing recurse per level, and a
// guard nested 2,000 deep or a chain of 60,000 '+' overflowed the stack. A guard of the shipped
// charts is a few terms; these leave room for any written by hand.
constexpr size_t kMaxExpressionChars = 4096;
constexpr int kMaxExpressionDepth = 256;

using NodePtr = std::shared_ptr<const Expression::Node>;
using Kind = Expression::Node::Kind;

class Parser {
 public:
  explicit Parser(const std::string& t) : t_(t) {}

  NodePtr parse() {
    if (t_.size() > kMaxExpressionChars)
      throw ExpressionError(
          fmt::format("expression of {} characters: more than {}", t_.size(), kMaxExpressionChars));
    auto n = binary(0);
    skip();
    if (i_ != t_.size()) fail("unexpected '" + t_.substr(i_, 1) + "'");
    return n;
  }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    throw ExpressionError(fmt::format("expression '{}', at character {}: {}", t_, i_ + 1, what));
  }
  void skip() {
    while (i_ < t_.size() && std::isspace(static_cast<unsigned char>(t_[i_]))) ++i_;
  }
  bool eat(const std::string& op) {
    skip();
    if (t_.compare(i_, op.size(), op) != 0) return false;
    i_ += op.size();
    return true;
  }
  NodePtr make(Kind k, std::string name, NodePtr a = nullptr, NodePtr b = nullptr,
               Value v = 0.0) const {
    auto n = std::make_shared<Expression::Node>();
    n->kind = k;
    n->name = std::move(name);
    n->depth = 1 + std::max(a ? a->depth : 0, b ? b->depth : 0);
    n->a = std::move(a);
    n->b = std::move(b);
    n->value = std::move(v);
    if (n->depth > kMaxExpressionDepth)
      fail(fmt::format("nested more than {} operations deep", kMaxExpressionDepth));
    return n;
  }
  // The parser's own recursion (a '(' or a unary operator before any node is made), bounded alike.
  struct Nesting {
    explicit Nesting(Parser& p) : p_(p) {
      if (++p_.nesting_ > kMaxExpressionDepth)
        p_.fail(fmt::format("nested more than {} deep", kMaxExpressionDepth));
    }
    ~Nesting() { --p_.nesting_; }
    Parser& p_;
  };

  // Precedence climbing over binary operators, loosest first.
  NodePtr binary(int level) {
    static const std::vector<std::vector<std::string>> kLevels = {
        {"||"}, {"&&"}, {"==", "!="}, {"<=", ">=", "<", ">"}, {"+", "-"}, {"*", "/"}};
    if (level == static_cast<int>(kLevels.size())) return unary();
    auto left = binary(level + 1);
    for (;;) {
      bool matched = false;
      for (const auto& op : kLevels[level]) {
        if (eat(op)) {
          left = make(Kind::binary, op, left, binary(level + 1));
          matched = true;
          break;
        }
      }
      if (!matched) return left;
    }
  }

  NodePtr unary() {
    const Nesting nest(*this);
    skip();
    if (i_ < t_.size() && t_[i_] == '!' && (i_ + 1 >= t_.size() || t_[i_ + 1] != '=')) {
      ++i_;
      return make(Kind::unary, "!", unary());
    }
    if (eat("-")) return make(Kind::unary, "-", unary());
    return primary();
  }

  NodePtr primary() {
    skip();
    if (i_ >= t_.size()) fail("expression ends early");
    const char c = t_[i_];
    if (c == '(') {
      ++i_;
      auto n = binary(0);
      if (!eat(")")) fail("')' expected");
      return n;
    }
    if (c == '\'' || c == '"') {
      const size_t end = t_.find(c, i_ + 1);
      if (end == std::string::npos) fail("unterminated string");
      auto n = make(Kind::literal, "", nullptr, nullptr, t_.substr(i_ + 1, end - i_ - 1));
      i_ = end + 1;
      return n;
    }
    if (std::isdigit(static_cast<unsigned char>(c)) || c == '.') {
      size_t used = 0;
      double v = 0;
      try {
        v = std::stod(t_.substr(i_), &used);
      } catch (const std::exception&) {
        fail("bad number");
      }
      i_ += used;
      return make(Kind::literal, "", nullptr, nullptr, v);
    }
    if (std::isalpha(static_cast<unsigned char>(c)) || c == '_') {
      size_t j = i_;
      while (j < t_.size() &&
             (std::isalnum(static_cast<unsigned char>(t_[j])) || t_[j] == '_' || t_[j] == '.'))
        ++j;
      const std::string id = t_.substr(i_, j - i_);
      i_ = j;
      if (id == "true") return make(Kind::literal, "", nullptr, nullptr, true);
      if (id == "false") return make(Kind::literal, "", nullptr, nullptr, false);
      if (id == "In") {
        if (!eat("(")) fail("In needs ('state id')");
        skip();
        if (i_ >= t_.size() || (t_[i_] != '\'' && t_[i_] != '"'))
          fail("In needs a quoted state id");
        const char q = t_[i_];
        const size_t end = t_.find(q, i_ + 1);
        if (end == std::string::npos) fail("unterminated string");
        auto n = make(Kind::in_state, t_.substr(i_ + 1, end - i_ - 1));
        i_ = end + 1;
        if (!eat(")")) fail("')' expected after In('...'");
        return n;
      }
      return make(Kind::variable, id);
    }
    fail(std::string("unexpected '") + c + "'");
  }

  const std::string& t_;
  size_t i_ = 0;
  int nesting_ = 0;
};

double number(const Value& v, const std::string& op, const std::string& text) {
  if (const auto* d = std::get_if<double>(&v)) return *d;
  throw ExpressionError(
      fmt::format("expression '{}': '{}' needs numbers, got '{}'", text, op, to_string(v)));
}

Value eval(const Expression::Node& n, const Scope& s, const std::string& text) {
  switch (n.kind) {
    case Kind::literal:
      return n.value;
    case Kind::variable: {
      const Value* v = s.lookup ? s.lookup(n.name) : nullptr;
      if (!v)
        throw ExpressionError(fmt::format("expression '{}': unknown variable '{}'", text, n.name));
      return *v;
    }
    case Kind::in_state:
      return s.in_state ? s.in_state(n.name) : false;
    case Kind::unary: {
      const Value a = eval(*n.a, s, text);
      if (n.name == "!") return !truthy(a);
      return -number(a, "-", text);
    }
    case Kind::binary: {
      const std::string& op = n.name;
      if (op == "&&") return truthy(eval(*n.a, s, text)) && truthy(eval(*n.b, s, text));
      if (op == "||") return truthy(eval(*n.a, s, text)) || truthy(eval(*n.b, s, text));
      const Value a = eval(*n.a, s, text), b = eval(*n.b, s, text);
      if (op == "==") return a == b;
      if (op == "!=") return a != b;
      if (op == "+" &&
          (std::holds_alternative<std::string>(a) || std::holds_alternative<std::string>(b)))
        return to_string(a) + to_string(b);
      const double x = number(a, op, text), y = number(b, op, text);
      if (op == "+") return x + y;
      if (op == "-") return x - y;
      if (op == "*") return x * y;
      if (op == "/") {
        if (y == 0) throw ExpressionError(fmt::format("expression '{}': division by zero", text));
        return x / y;
      }
      if (op == "<") return x < y;
      if (op == "<=") return x <= y;
      if (op == ">") return x > y;
      if (op == ">=") return x >= y;
      break;
    }
  }
  throw ExpressionError(fmt::format("expression '{}': cannot evaluate", text));
}

}  // namespace

Expression Expression::parse(const std::string& text) {
  Expression e;
  e.text_ = text;
  e.root_ = Parser(text).parse();
  return e;
}

Value Expression::evaluate(const Scope& scope) const {
  if (!root_) throw ExpressionError("empty expression");
  return eval(*root_, scope, text_);
}

}  // namespace afford::statechart
