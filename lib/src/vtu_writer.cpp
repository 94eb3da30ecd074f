// VTK XML unstructured-grid writer (vtu.hpp). Format: VTK "File Formats"
// document, section "XML File Formats", UnstructuredGrid with inline ASCII
// DataArrays; cell type 1 = VTK_VERTEX.
#include <iomanip>
#include <stdexcept>

#include "sphv/atomic_file.hpp"
#include "sphv/vtu.hpp"

namespace sphv {

namespace {
void check_name(const std::string& name) {
  if (name.empty()) throw std::invalid_argument("vtu: a field needs a name");
  for (char c : name)
    if (c == '"' || c == '<' || c == '>' || c == '&')
      throw std::invalid_argument("vtu: field name '" + name + "' contains a character XML forbids");
}
}  // namespace

template <int D>
void write_vtu(const std::filesystem::path& path, const std::vector<Vec<D>>& points,
               const std::vector<VtuField>& fields) {
  const std::size_t n = points.size();
  for (const auto& f : fields) {
    check_name(f.name);
    if (f.components < 1 || f.values.size() != n * static_cast<std::size_t>(f.components))
      throw std::invalid_argument("vtu: field '" + f.name + "' has " +
                                  std::to_string(f.values.size()) + " values for " +
                                  std::to_string(n) + " points x " +
                                  std::to_string(f.components) + " components");
  }
  AtomicFile file(path);
  std::ostream& o = file.stream();
  o << std::setprecision(17);
  o << "<?xml version=\"1.0\"?>\n"
       "<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
       "<UnstructuredGrid>\n"
    << "<Piece NumberOfPoints=\"" << n << "\" NumberOfCells=\"" << n << "\">\n";
  o << "<PointData>\n";
  for (const auto& f : fields) {
    o << "<DataArray type=\"Float64\" Name=\"" << f.name << "\" NumberOfComponents=\""
      << f.components << "\" format=\"ascii\">\n";
    for (std::size_t i = 0; i < f.values.size(); ++i)
      o << f.values[i] << ((i + 1) % static_cast<std::size_t>(f.components) == 0 ? '\n' : ' ');
    o << "</DataArray>\n";
  }
  o << "</PointData>\n<Points>\n"
       "<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  for (const auto& p : points) {
    for (int k = 0; k < 3; ++k) o << (k < D ? p[k] : 0.0) << (k < 2 ? ' ' : '\n');
  }
  o << "</DataArray>\n</Points>\n<Cells>\n"
       "<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
  for (std::size_t i = 0; i < n; ++i) o << i << '\n';
  o << "</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
  for (std::size_t i = 0; i < n; ++i) o << i + 1 << '\n';
  o << "</DataArray>\n<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n";
  for (std::size_t i = 0; i < n; ++i) o << "1\n";
  o << "</DataArray>\n</Cells>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n";
  file.commit();
}

template <int D>
VtuField vtu_vector(std::string name, const std::vector<Vec<D>>& v) {
  VtuField f{std::move(name), 3, {}};
  f.values.reserve(3 * v.size());
  for (const auto& x : v)
    for (int k = 0; k < 3; ++k) f.values.push_back(k < D ? x[k] : 0.0);
  return f;
}

template void write_vtu<2>(const std::filesystem::path&, const std::vector<Vec<2>>&,
                           const std::vector<VtuField>&);
template void write_vtu<3>(const std::filesystem::path&, const std::vector<Vec<3>>&,
                           const std::vector<VtuField>&);
template VtuField vtu_vector<2>(std::string, const std::vector<Vec<2>>&);
template VtuField vtu_vector<3>(std::string, const std::vector<Vec<3>>&);

}  // namespace sphv
