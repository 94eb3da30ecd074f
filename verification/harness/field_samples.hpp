#pragma once
// A manufactured field sampled at one level's particles, and its exact
// derivatives at the fluid particles. A level's operator cases differ in the
// formula far more often than in the field (a study runs every formula on
// every field), and evaluating an expression and its symbolic derivatives at
// every particle costs as much as a cached operator: each (field, quantity)
// is sampled once per level and shared. The samples are the numbers each
// case computed for itself before, so no result changes.
#include <map>
#include <string>
#include <vector>

#include "sphv/particles.hpp"

namespace sphv::harness {

template <int D>
class FieldSamples {
 public:
  explicit FieldSamples(const ParticleSet<D>& ps) : ps_(ps) {}
  FieldSamples(const FieldSamples&) = delete;
  FieldSamples& operator=(const FieldSamples&) = delete;

  /// Scalar field "E": f at every particle; grad f and lap f at the fluid
  /// particles (NaN at the band's, which no case scores).
  const std::vector<double>& values(const std::string& expr);
  const std::vector<Vec<D>>& gradients(const std::string& expr);
  const std::vector<double>& laplacians(const std::string& expr);
  /// Vector field "E1;E2[;E3]": w at every particle; div w at the fluid particles.
  const std::vector<Vec<D>>& vector_values(const std::string& expr);
  const std::vector<double>& divergences(const std::string& expr);

 private:
  const ParticleSet<D>& ps_;
  std::map<std::string, std::vector<double>> values_, laplacians_, divergences_;
  std::map<std::string, std::vector<Vec<D>>> gradients_, vector_values_;
};

}  // namespace sphv::harness
