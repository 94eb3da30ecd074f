#include "expr/ast.hpp"

#include <array>
#include <utility>

namespace sphv::expr::detail {

namespace {
constexpr std::array<std::pair<Fn, std::string_view>, 13> kFunctions = {{
    {Fn::Sin, "sin"},   {Fn::Cos, "cos"},   {Fn::Tan, "tan"},   {Fn::Exp, "exp"},
    {Fn::Log, "log"},   {Fn::Sqrt, "sqrt"}, {Fn::Abs, "abs"},   {Fn::Sinh, "sinh"},
    {Fn::Cosh, "cosh"}, {Fn::Tanh, "tanh"}, {Fn::Asin, "asin"}, {Fn::Acos, "acos"},
    {Fn::Atan, "atan"},
}};
}  // namespace

NodePtr number(double value, std::string text) {
  auto n = std::make_shared<Node>();
  n->op = Op::Number;
  n->value = value;
  n->text = std::move(text);
  return n;
}
NodePtr variable(int axis) {
  auto n = std::make_shared<Node>();
  n->op = Op::Variable;
  n->variable = axis;
  return n;
}
NodePtr constant(Op pi_or_euler) {
  auto n = std::make_shared<Node>();
  n->op = pi_or_euler;
  return n;
}
NodePtr unary(Op op, NodePtr a) {
  auto n = std::make_shared<Node>();
  n->op = op;
  n->args = {std::move(a)};
  return n;
}
NodePtr binary(Op op, NodePtr a, NodePtr b) {
  auto n = std::make_shared<Node>();
  n->op = op;
  n->args = {std::move(a), std::move(b)};
  return n;
}
NodePtr call(Fn fn, NodePtr a) {
  auto n = std::make_shared<Node>();
  n->op = Op::Call;
  n->fn = fn;
  n->args = {std::move(a)};
  return n;
}

std::string_view fn_name(Fn fn) {
  for (const auto& [f, name] : kFunctions)
    if (f == fn) return name;
  return "?";
}
bool parse_fn(std::string_view name, Fn& out) {
  for (const auto& [f, n] : kFunctions)
    if (n == name) {
      out = f;
      return true;
    }
  return false;
}

}  // namespace sphv::expr::detail
