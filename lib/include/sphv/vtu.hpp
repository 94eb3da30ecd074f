#pragma once
// VTK XML unstructured-grid files (.vtu, ASCII) of particle fields, which
// ParaView and VisIt open directly: every particle is a VTK_VERTEX cell, each
// field a PointData array. Written atomically (atomic_file.hpp).
#include <filesystem>
#include <string>
#include <vector>

#include "sphv/vec.hpp"

namespace sphv {

/// One PointData array: `components` values per point (1 scalar, 3 vector).
struct VtuField {
  std::string name;
  int components = 1;
  std::vector<double> values;  ///< size = points * components, point-major
};

/// Writes `points` (2D points get z = 0) and the fields. Throws
/// std::invalid_argument when a field's size does not match or its name is
/// empty or contains a character that would break the XML attribute.
template <int D>
void write_vtu(const std::filesystem::path& path, const std::vector<Vec<D>>& points,
               const std::vector<VtuField>& fields);

/// A vector field as a 3-component VtuField (2D vectors padded with z = 0).
template <int D>
VtuField vtu_vector(std::string name, const std::vector<Vec<D>>& v);

}  // namespace sphv
