#pragma once
// The named manufactured solutions of the default study (issue 3). A study
// names a field ("trig") or gives its own expression; the exact gradient,
// Laplacian and divergence are always derived symbolically (expr/field.hpp),
// never typed here.
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace sphv::harness {

struct FieldDef {
  std::string name;
  std::string expr;     ///< scalar "E", or vector "E1;E2[;E3]"
  bool vector = false;
  std::string why;      ///< what the field tests
};

/// Built-in fields for dimension 2 or 3.
const std::vector<FieldDef>& builtin_fields(int dim);
std::optional<FieldDef> builtin_field(std::string_view name, int dim);

}  // namespace sphv::harness
