#pragma once
// The expression tree shared by the parser, the printer, the evaluator and
// the GiNaC bridge (internal to sphv_expr; users see field.hpp).
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace sphv::expr::detail {

enum class Op { Number, Variable, Pi, Euler, Negate, Add, Subtract, Multiply, Divide, Power, Call };

/// Functions of one argument (pow(a, b) is parsed into Op::Power).
enum class Fn { Sin, Cos, Tan, Exp, Log, Sqrt, Abs, Sinh, Cosh, Tanh, Asin, Acos, Atan };

struct Node;
using NodePtr = std::shared_ptr<const Node>;

struct Node {
  Op op = Op::Number;
  double value = 0.0;  ///< Op::Number
  std::string text;    ///< Op::Number: its exact spelling (e.g. "2.5" or "1/3")
  int variable = 0;    ///< Op::Variable: 0, 1, 2 for x, y, z
  Fn fn = Fn::Sin;     ///< Op::Call
  std::vector<NodePtr> args;
};

NodePtr number(double value, std::string text);
NodePtr variable(int axis);
NodePtr constant(Op pi_or_euler);
NodePtr unary(Op op, NodePtr a);
NodePtr binary(Op op, NodePtr a, NodePtr b);
NodePtr call(Fn fn, NodePtr a);

std::string_view fn_name(Fn fn);
/// The function named `name`, if it is one of the grammar's.
bool parse_fn(std::string_view name, Fn& out);

/// Parses `text` (grammar in field.hpp); throws ParseError.
NodePtr parse(std::string_view text, int dim);
/// Prints the tree as parseable text with the fewest parentheses.
std::string print(const NodePtr& n);
/// d/d(axis) of the tree, derived symbolically with GiNaC (symbolic.cpp).
NodePtr differentiate(const NodePtr& n, int axis);
/// The sum of the d/d(axis) of each tree (divergence when trees[k] is component k).
NodePtr divergence(const std::vector<NodePtr>& components);
/// The Laplacian sum_k d2/d(axis_k)^2 in `dim` dimensions.
NodePtr laplacian(const NodePtr& n, int dim);

}  // namespace sphv::expr::detail
