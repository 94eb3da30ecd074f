// Prints an expression tree as text the parser reads back to the same tree
// shape, with parentheses only where precedence needs them.
#include "expr/ast.hpp"

namespace sphv::expr::detail {

namespace {

// Binding strength: sums < products < unary minus < powers < atoms.
int precedence(const Node& n) {
  switch (n.op) {
    case Op::Add:
    case Op::Subtract:
      return 1;
    case Op::Multiply:
    case Op::Divide:
      return 2;
    case Op::Negate:
      return 3;
    case Op::Power:
      return 4;
    default:
      return 5;
  }
}

void emit(const NodePtr& n, std::string& out);

void emit_wrapped(const NodePtr& n, bool wrap, std::string& out) {
  if (wrap) out += '(';
  emit(n, out);
  if (wrap) out += ')';
}

void emit(const NodePtr& n, std::string& out) {
  const int p = precedence(*n);
  switch (n->op) {
    case Op::Number:
      out += n->text;
      return;
    case Op::Variable:
      out += static_cast<char>('x' + n->variable);
      return;
    case Op::Pi:
      out += "pi";
      return;
    case Op::Euler:
      out += "e";
      return;
    case Op::Negate:
      // "--x" reads back as -(-x): a chain of negations is printed without
      // parentheses, so that its printed form nests no deeper than the text
      // it was parsed from (the parser's nesting limit; a fuzzer finding).
      out += '-';
      emit_wrapped(n->args[0], precedence(*n->args[0]) < p, out);
      return;
    case Op::Add:
    case Op::Subtract:
      emit_wrapped(n->args[0], precedence(*n->args[0]) < p, out);
      out += n->op == Op::Add ? " + " : " - ";
      emit_wrapped(n->args[1], precedence(*n->args[1]) <= p, out);
      return;
    case Op::Multiply:
    case Op::Divide:
      emit_wrapped(n->args[0], precedence(*n->args[0]) < p, out);
      out += n->op == Op::Multiply ? "*" : "/";
      emit_wrapped(n->args[1], precedence(*n->args[1]) <= p, out);
      return;
    case Op::Power:
      emit_wrapped(n->args[0], precedence(*n->args[0]) <= p, out);
      out += '^';
      emit_wrapped(n->args[1], precedence(*n->args[1]) < p, out);
      return;
    case Op::Call:
      out += fn_name(n->fn);
      out += '(';
      emit(n->args[0], out);
      out += ')';
      return;
  }
}

}  // namespace

std::string print(const NodePtr& n) {
  std::string out;
  emit(n, out);
  return out;
}

}  // namespace sphv::expr::detail
