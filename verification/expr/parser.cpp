// A recursive-descent parser for the field-expression grammar of field.hpp:
//
//   sum     := product (('+' | '-') product)*
//   product := unary (('*' | '/') unary)*
//   unary   := ('-' | '+') unary | power
//   power   := primary (('^' | '**') unary)?      right-associative: 2^3^2 = 2^9
//   primary := number | name | name '(' args ')' | '(' sum ')'
//
// so -x^2 = -(x^2) and 2^-1 = 0.5, as in mathematics.
#include <cctype>
#include <cstdlib>
#include <string>

#include "expr/ast.hpp"
#include "expr/field.hpp"

namespace sphv::expr::detail {

namespace {

/// Deeper nesting than this is refused (it would exhaust the parser's stack).
constexpr int kMaxNesting = 400;  // counts unary and primary frames: ~200 parentheses

class Parser {
 public:
  Parser(std::string_view text, int dim) : s_(text), dim_(dim) {}

  NodePtr run() {
    skip();
    if (pos_ == s_.size()) fail("empty expression", 0);
    NodePtr n = sum();
    skip();
    if (pos_ != s_.size()) fail("unexpected '" + std::string(1, s_[pos_]) + "'", pos_);
    return n;
  }

 private:
  std::string_view s_;
  int dim_;
  std::size_t pos_ = 0;
  int depth_ = 0;

  [[noreturn]] void fail(const std::string& what, std::size_t at) const {
    throw ParseError("in expression '" + std::string(s_) + "' at character " +
                         std::to_string(at + 1) + ": " + what,
                     at);
  }
  void skip() {
    while (pos_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[pos_]))) ++pos_;
  }
  bool eat(char c) {
    skip();
    if (pos_ < s_.size() && s_[pos_] == c) {
      ++pos_;
      return true;
    }
    return false;
  }
  bool at_end() {
    skip();
    return pos_ == s_.size();
  }
  struct Nest {
    Parser& p;
    explicit Nest(Parser& q) : p(q) {
      if (++p.depth_ > kMaxNesting) p.fail("expression nested too deeply", p.pos_);
    }
    ~Nest() { --p.depth_; }
  };

  NodePtr sum() {
    NodePtr a = product();
    while (true) {
      if (eat('+')) a = binary(Op::Add, a, product());
      else if (eat('-')) a = binary(Op::Subtract, a, product());
      else return a;
    }
  }
  NodePtr product() {
    NodePtr a = unary_();
    while (true) {
      skip();
      if (pos_ + 1 < s_.size() && s_[pos_] == '*' && s_[pos_ + 1] == '*') return a;  // power
      if (eat('*')) a = binary(Op::Multiply, a, unary_());
      else if (eat('/')) a = binary(Op::Divide, a, unary_());
      else return a;
    }
  }
  NodePtr unary_() {
    Nest guard(*this);
    if (eat('-')) return unary(Op::Negate, unary_());
    if (eat('+')) return unary_();
    return power();
  }
  NodePtr power() {
    NodePtr base = primary();
    skip();
    if (eat('^')) return binary(Op::Power, base, unary_());
    if (pos_ + 1 < s_.size() && s_[pos_] == '*' && s_[pos_ + 1] == '*') {
      pos_ += 2;
      return binary(Op::Power, base, unary_());
    }
    return base;
  }
  NodePtr primary() {
    Nest guard(*this);
    skip();
    if (pos_ == s_.size()) fail("expression ends where a value is expected", pos_);
    const char c = s_[pos_];
    if (c == '(') {
      ++pos_;
      NodePtr n = sum();
      if (!eat(')')) fail("missing ')'", pos_);
      return n;
    }
    if (std::isdigit(static_cast<unsigned char>(c)) || c == '.') return number_();
    if (std::isalpha(static_cast<unsigned char>(c)) || c == '_') return name();
    fail("unexpected '" + std::string(1, c) + "'", pos_);
  }
  NodePtr number_() {
    const std::size_t start = pos_;
    auto digits = [&] {
      std::size_t n = 0;
      while (pos_ < s_.size() && std::isdigit(static_cast<unsigned char>(s_[pos_]))) ++pos_, ++n;
      return n;
    };
    std::size_t nd = digits();
    if (pos_ < s_.size() && s_[pos_] == '.') {
      ++pos_;
      nd += digits();
    }
    if (nd == 0) fail("malformed number", start);
    if (pos_ < s_.size() && (s_[pos_] == 'e' || s_[pos_] == 'E')) {
      // An exponent only if digits follow (so "2e" is refused, not read as 2*e).
      std::size_t save = pos_++;
      if (pos_ < s_.size() && (s_[pos_] == '+' || s_[pos_] == '-')) ++pos_;
      if (digits() == 0) {
        pos_ = save;
        fail("malformed exponent in number", start);
      }
    }
    const std::string text(s_.substr(start, pos_ - start));
    return number(std::strtod(text.c_str(), nullptr), text);
  }
  NodePtr name() {
    const std::size_t start = pos_;
    while (pos_ < s_.size() &&
           (std::isalnum(static_cast<unsigned char>(s_[pos_])) || s_[pos_] == '_'))
      ++pos_;
    const std::string_view id = s_.substr(start, pos_ - start);
    skip();
    const bool is_call = pos_ < s_.size() && s_[pos_] == '(';
    if (!is_call) {
      if (id == "x" || id == "y" || id == "z") {
        const int axis = id[0] - 'x';
        if (axis >= dim_)
          fail("variable '" + std::string(id) + "' is not allowed in " + std::to_string(dim_) +
                   "D (the particle set has no z column)",
               start);
        return variable(axis);
      }
      if (id == "pi") return constant(Op::Pi);
      if (id == "e") return constant(Op::Euler);
      Fn f;
      if (parse_fn(id, f) || id == "pow") fail("function '" + std::string(id) + "' needs '('", start);
      fail("unknown name '" + std::string(id) +
               "' (variables x, y, z; constants pi, e; functions sin cos tan exp log sqrt abs "
               "sinh cosh tanh asin acos atan pow)",
           start);
    }
    ++pos_;  // '('
    if (id == "pow") {
      NodePtr a = sum();
      if (!eat(',')) fail("pow needs two arguments: pow(a, b)", pos_);
      NodePtr b = sum();
      if (!eat(')')) fail("missing ')' after the arguments of pow", pos_);
      return binary(Op::Power, a, b);
    }
    Fn f;
    if (!parse_fn(id, f)) fail("unknown function '" + std::string(id) + "'", start);
    NodePtr a = sum();
    if (eat(',')) fail("function '" + std::string(id) + "' takes one argument", pos_ - 1);
    if (!eat(')')) fail("missing ')' after the argument of " + std::string(id), pos_);
    return call(f, a);
  }
};

}  // namespace

NodePtr parse(std::string_view text, int dim) {
  if (dim != 2 && dim != 3) throw std::invalid_argument("expression dimension must be 2 or 3");
  return Parser(text, dim).run();
}

}  // namespace sphv::expr::detail
