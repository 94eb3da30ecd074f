#include "expr/program.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace sphv::expr::detail {

namespace {

/// Integer exponents up to this magnitude are evaluated by repeated
/// multiplication (exact for x^2, and faster than std::pow).
constexpr int kMaxIntegerPower = 64;

double apply(Fn f, double u) {
  switch (f) {
    case Fn::Sin: return std::sin(u);
    case Fn::Cos: return std::cos(u);
    case Fn::Tan: return std::tan(u);
    case Fn::Exp: return std::exp(u);
    case Fn::Log: return std::log(u);
    case Fn::Sqrt: return std::sqrt(u);
    case Fn::Abs: return std::abs(u);
    case Fn::Sinh: return std::sinh(u);
    case Fn::Cosh: return std::cosh(u);
    case Fn::Tanh: return std::tanh(u);
    case Fn::Asin: return std::asin(u);
    case Fn::Acos: return std::acos(u);
    case Fn::Atan: return std::atan(u);
  }
  return std::nan("");
}

double int_power(double x, int n) {
  const bool invert = n < 0;
  unsigned m = static_cast<unsigned>(invert ? -n : n);
  double r = 1.0, b = x;
  while (m) {
    if (m & 1u) r *= b;
    b *= b;
    m >>= 1;
  }
  return invert ? 1.0 / r : r;
}

double binary_op(Op op, double a, double b) {
  switch (op) {
    case Op::Add: return a + b;
    case Op::Subtract: return a - b;
    case Op::Multiply: return a * b;
    case Op::Divide: return a / b;
    case Op::Power: return std::pow(a, b);
    default: return std::nan("");
  }
}

bool small_integer(double v, int& n) {
  if (v != std::trunc(v) || std::abs(v) > kMaxIntegerPower) return false;
  n = static_cast<int>(v);
  return true;
}

}  // namespace

Program::Program(const NodePtr& tree) { emit(tree, 1); }

// Evaluates n if it does not depend on x, y, z.
bool Program::fold(const NodePtr& n, double& value) const {
  switch (n->op) {
    case Op::Number: value = n->value; return true;
    case Op::Pi: value = std::numbers::pi; return true;
    case Op::Euler: value = std::numbers::e; return true;
    case Op::Variable: return false;
    case Op::Negate:
      if (!fold(n->args[0], value)) return false;
      value = -value;
      return true;
    case Op::Call:
      if (!fold(n->args[0], value)) return false;
      value = apply(n->fn, value);
      return true;
    default: {
      double a, b;
      if (!fold(n->args[0], a) || !fold(n->args[1], b)) return false;
      value = binary_op(n->op, a, b);
      return true;
    }
  }
}

void Program::emit(const NodePtr& n, int depth) {
  if (depth > kMaxStack) throw std::length_error("expression too deeply nested to evaluate");
  max_depth_ = std::max(max_depth_, depth);
  double c;
  if (fold(n, c)) {
    code_.push_back({Code::Constant, Fn::Sin, 0, c});
    return;
  }
  switch (n->op) {
    case Op::Variable:
      code_.push_back({Code::Variable, Fn::Sin, n->variable, 0.0});
      return;
    case Op::Negate:
      emit(n->args[0], depth);
      code_.push_back({Code::Negate});
      return;
    case Op::Call:
      emit(n->args[0], depth);
      code_.push_back({Code::Call, n->fn});
      return;
    case Op::Power: {
      double p;
      int k;
      if (fold(n->args[1], p)) {
        if (small_integer(p, k)) {
          emit(n->args[0], depth);
          code_.push_back({Code::PowerInt, Fn::Sin, k});
          return;
        }
        if (p == 0.5) {
          emit(n->args[0], depth);
          code_.push_back({Code::Sqrt});
          return;
        }
      }
      break;
    }
    default:
      break;
  }
  emit(n->args[0], depth);
  emit(n->args[1], depth + 1);
  const Code code = n->op == Op::Add        ? Code::Add
                    : n->op == Op::Subtract ? Code::Subtract
                    : n->op == Op::Multiply ? Code::Multiply
                    : n->op == Op::Divide   ? Code::Divide
                                            : Code::Power;
  code_.push_back({code});
}

double Program::eval(const std::array<double, 3>& xyz) const {
  double stack[kMaxStack];
  int top = -1;
  for (const Instr& in : code_) {
    switch (in.code) {
      case Code::Constant: stack[++top] = in.value; break;
      case Code::Variable: stack[++top] = xyz[static_cast<std::size_t>(in.n)]; break;
      case Code::Negate: stack[top] = -stack[top]; break;
      case Code::Call: stack[top] = apply(in.fn, stack[top]); break;
      case Code::PowerInt: stack[top] = int_power(stack[top], in.n); break;
      case Code::Sqrt: stack[top] = std::sqrt(stack[top]); break;
      case Code::Add: --top; stack[top] += stack[top + 1]; break;
      case Code::Subtract: --top; stack[top] -= stack[top + 1]; break;
      case Code::Multiply: --top; stack[top] *= stack[top + 1]; break;
      case Code::Divide: --top; stack[top] /= stack[top + 1]; break;
      case Code::Power: --top; stack[top] = std::pow(stack[top], stack[top + 1]); break;
    }
  }
  return stack[0];
}

}  // namespace sphv::expr::detail
