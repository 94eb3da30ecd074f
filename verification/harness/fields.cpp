#include "harness/fields.hpp"

namespace sphv::harness {

const std::vector<FieldDef>& builtin_fields(int dim) {
  // Scalar fields: the thesis's (paper §2.2.1: f = C, x + 2y + 1, Ax^2 + By^2 + C,
  // x^2 + y^2) and two smooth non-polynomial ones for truncation-error rates.
  static const std::vector<FieldDef> k2 = {
      {"constant-1", "1", false, "f = C, C = 1 (thesis: DGAF exact, BGAF/SGAF not)"},
      {"constant-10", "10", false, "f = C, C = 10 (errors of BGAF/SGAF grow with C)"},
      {"constant-100", "100", false, "f = C, C = 100"},
      {"linear", "x + 2*y + 1", false, "the thesis's linear field; corrected gradient exact"},
      {"quadratic", "x^2 + y^2", false, "the thesis's Laplacian test (exact 4)"},
      {"quadratic-abc", "3*x^2 + 2*y^2 + 5", false, "A x^2 + B y^2 + C, A=3 B=2 C=5"},
      {"trig", "sin(pi*x)*sin(pi*y)", false, "smooth, non-polynomial"},
      {"exp-cos", "exp(x)*cos(y)", false, "harmonic (exact Laplacian 0)"},
      {"vec-constant", "1; 2", true, "constant vector field (divergence 0)"},
      {"vec-linear", "2*x + y; x + 3*y", true, "linear vector field (divergence 5)"},
      {"div-free", "sin(pi*x)*cos(pi*y); -cos(pi*x)*sin(pi*y)", true, "divergence-free"},
      {"div-trig", "sin(pi*x)*cos(pi*y); cos(pi*x)*sin(pi*y)", true,
       "known divergence 2 pi cos(pi x) cos(pi y)"},
  };
  static const std::vector<FieldDef> k3 = {
      {"constant-1", "1", false, "f = C, C = 1"},
      {"constant-10", "10", false, "f = C, C = 10"},
      {"constant-100", "100", false, "f = C, C = 100"},
      {"linear", "x + 2*y + 3*z + 1", false, "linear; corrected gradient exact"},
      {"quadratic", "x^2 + y^2 + z^2", false, "exact Laplacian 6"},
      {"quadratic-abc", "3*x^2 + 2*y^2 + z^2 + 5", false, "A x^2 + B y^2 + C' z^2 + C"},
      {"trig", "sin(pi*x)*sin(pi*y)*sin(pi*z)", false, "the 3D analogue of trig"},
      {"exp-cos", "exp(x)*cos(y)", false, "harmonic (exact Laplacian 0)"},
      {"vec-constant", "1; 2; 3", true, "constant vector field (divergence 0)"},
      {"vec-linear", "2*x + y; x + 3*y; z", true, "linear vector field (divergence 6)"},
      {"div-free", "sin(pi*y); sin(pi*z); sin(pi*x)", true, "divergence-free"},
      {"div-trig", "sin(pi*x)*cos(pi*y); cos(pi*x)*sin(pi*y); sin(pi*z)", true,
       "known divergence 2 pi cos(pi x) cos(pi y) + pi cos(pi z)"},
  };
  return dim == 3 ? k3 : k2;
}

std::optional<FieldDef> builtin_field(std::string_view name, int dim) {
  for (const auto& f : builtin_fields(dim))
    if (f.name == name) return f;
  return std::nullopt;
}

}  // namespace sphv::harness
