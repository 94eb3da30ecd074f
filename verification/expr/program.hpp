#pragma once
// A compiled expression: the tree flattened into postfix instructions with
// constants folded, evaluated on a fixed-size stack (no allocation, no
// virtual call, no GiNaC per evaluation).
#include <array>
#include <vector>

#include "expr/ast.hpp"

namespace sphv::expr::detail {

/// Deepest evaluation stack a compiled expression may need (parse nesting is
/// limited well below this; deeper trees are refused at compile time).
inline constexpr int kMaxStack = 512;

class Program {
 public:
  explicit Program(const NodePtr& tree);
  double eval(const std::array<double, 3>& xyz) const;
  /// The value if the expression does not depend on x, y, z.
  bool is_constant() const { return code_.size() == 1 && code_[0].code == Code::Constant; }

 private:
  enum class Code : unsigned char {
    Constant, Variable, Negate, Add, Subtract, Multiply, Divide, Power, PowerInt, Sqrt, Call
  };
  struct Instr {
    Code code;
    Fn fn = Fn::Sin;
    int n = 0;  ///< variable index or integer exponent
    double value = 0.0;
  };
  bool fold(const NodePtr& n, double& value) const;
  void emit(const NodePtr& n, int depth);
  std::vector<Instr> code_;
  int max_depth_ = 0;
};

}  // namespace sphv::expr::detail
