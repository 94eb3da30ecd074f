#include "expr/field.hpp"

#include <utility>

#include "expr/ast.hpp"
#include "expr/program.hpp"

namespace sphv::expr {

struct Expression::Impl {
  Impl(detail::NodePtr t, int d) : tree(std::move(t)), text(detail::print(tree)), dim(d), program(tree) {}
  detail::NodePtr tree;
  std::string text;
  int dim;
  detail::Program program;
};

Expression Expression::parse(std::string_view text, int dim) {
  return Expression(std::make_shared<const Impl>(detail::parse(text, dim), dim));
}

double Expression::eval(double x, double y, double z) const { return impl_->program.eval({x, y, z}); }

Expression Expression::derivative(int axis) const {
  if (axis < 0 || axis >= impl_->dim)
    throw std::invalid_argument("derivative axis " + std::to_string(axis) + " outside " +
                                std::to_string(impl_->dim) + "D");
  return Expression(std::make_shared<const Impl>(detail::differentiate(impl_->tree, axis), impl_->dim));
}

Expression Expression::laplacian() const {
  return Expression(std::make_shared<const Impl>(detail::laplacian(impl_->tree, impl_->dim), impl_->dim));
}

Expression Expression::divergence(const std::vector<Expression>& components) {
  const int dim = static_cast<int>(components.size());
  if (dim != 2 && dim != 3) throw std::invalid_argument("divergence needs 2 or 3 components");
  std::vector<detail::NodePtr> trees;
  for (const auto& c : components) {
    if (c.dim() != dim) throw std::invalid_argument("divergence: component dimension mismatch");
    trees.push_back(c.impl_->tree);
  }
  return Expression(std::make_shared<const Impl>(detail::divergence(trees), dim));
}

bool Expression::is_constant() const { return impl_->program.is_constant(); }
const std::string& Expression::str() const { return impl_->text; }
int Expression::dim() const { return impl_->dim; }

ScalarField::ScalarField(std::string_view text, int dim)
    : f_(Expression::parse(text, dim)), lap_(f_.laplacian()) {
  for (int k = 0; k < dim; ++k) grad_.push_back(f_.derivative(k));
}

namespace {
std::vector<Expression> parse_components(const std::vector<std::string>& components, int dim) {
  if (static_cast<int>(components.size()) != dim)
    throw ParseError("a " + std::to_string(dim) + "D vector field needs " + std::to_string(dim) +
                         " components separated by ';', got " + std::to_string(components.size()),
                     0);
  std::vector<Expression> out;
  for (const auto& c : components) out.push_back(Expression::parse(c, dim));
  return out;
}
}  // namespace

VectorField::VectorField(const std::vector<std::string>& components, int dim)
    : c_(parse_components(components, dim)), div_(Expression::divergence(c_)) {}

VectorField VectorField::from_list(std::string_view list, int dim) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  while (true) {
    const auto semi = list.find(';', start);
    parts.emplace_back(list.substr(start, semi == std::string_view::npos ? semi : semi - start));
    if (semi == std::string_view::npos) break;
    start = semi + 1;
  }
  if (static_cast<int>(parts.size()) != dim)
    throw ParseError("vector field '" + std::string(list) + "': a " + std::to_string(dim) +
                         "D field needs " + std::to_string(dim) +
                         " components separated by ';', got " + std::to_string(parts.size()),
                     0);
  return VectorField(parts, dim);
}

}  // namespace sphv::expr
