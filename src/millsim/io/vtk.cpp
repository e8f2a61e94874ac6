// VTK XML PolyData writers (appended raw binary) and the atomically rewritten .pvd series.
#include "millsim/io/vtk.hpp"

#include <fmt/format.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <string_view>
#include <utility>

#include "millsim/core/error.hpp"
#include "millsim/io/files.hpp"

namespace millsim::io {

namespace {

constexpr std::string_view kByteOrder =
    std::endian::native == std::endian::little ? "LittleEndian" : "BigEndian";

std::string xml_escaped(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

// Collects the DataArray elements of one file and the appended block they point into: each array is
// a UInt64 byte count followed by the bytes, and its offset is counted from the block's start.
class AppendedArrays {
 public:
  template <typename T>
  std::string add(std::string_view vtk_type, std::string_view name, int components,
                  std::span<const T> values) {
    const std::uint64_t bytes = values.size_bytes();
    const std::size_t offset = block_.size();
    block_.append(reinterpret_cast<const char*>(&bytes), sizeof bytes);
    if (bytes > 0) block_.append(reinterpret_cast<const char*>(values.data()), values.size_bytes());
    return fmt::format(
        "<DataArray type=\"{}\" Name=\"{}\" NumberOfComponents=\"{}\" format=\"appended\" "
        "offset=\"{}\"/>\n",
        vtk_type, xml_escaped(name), components, offset);
  }
  const std::string& block() const { return block_; }

 private:
  std::string block_;
};

std::vector<double> flattened(std::span<const Vec3> vectors) {
  std::vector<double> flat;
  flat.reserve(3 * vectors.size());
  for (const Vec3& v : vectors) {
    flat.push_back(v.x());
    flat.push_back(v.y());
    flat.push_back(v.z());
  }
  return flat;
}

void check_array(const std::filesystem::path& path, const std::string& name, std::size_t size,
                 std::size_t points) {
  if (name.empty()) throw Error(fmt::format("{}: a point array has no name", path.string()));
  if (size != points) {
    throw Error(fmt::format("{}: point array \"{}\" has {} values for {} points", path.string(),
                            name, size, points));
  }
}

std::string point_data_xml(const std::filesystem::path& path, std::size_t points,
                           const std::vector<ScalarArray>& scalars,
                           const std::vector<VectorArray>& vectors, AppendedArrays& arrays) {
  std::string xml = "      <PointData>\n";
  for (const auto& a : scalars) {
    check_array(path, a.name, a.values.size(), points);
    xml += "        " + arrays.add("Float64", a.name, 1, a.values);
  }
  for (const auto& a : vectors) {
    check_array(path, a.name, a.values.size(), points);
    const std::vector<double> flat = flattened(a.values);
    xml += "        " + arrays.add("Float64", a.name, 3, std::span<const double>(flat));
  }
  return xml + "      </PointData>\n";
}

enum class CellKind { verts, polys };

// One .vtp file: points, point data and one cell block (vertices or polygons) given by its
// connectivity and end offsets.
void write_polydata(const std::filesystem::path& path, std::span<const Vec3> points_m,
                    const std::vector<ScalarArray>& scalars,
                    const std::vector<VectorArray>& vectors, CellKind kind,
                    const std::vector<std::int64_t>& connectivity,
                    const std::vector<std::int64_t>& offsets,
                    const std::vector<ScalarArray>& cell_scalars = {}) {
  AppendedArrays arrays;
  std::string point_data = point_data_xml(path, points_m.size(), scalars, vectors, arrays);
  // Cell data only where there is some: files without it stay as they were.
  if (!cell_scalars.empty()) {
    point_data += "      <CellData>\n";
    for (const auto& a : cell_scalars) {
      check_array(path, a.name, a.values.size(), offsets.size());
      point_data += "        " + arrays.add("Float64", a.name, 1, a.values);
    }
    point_data += "      </CellData>\n";
  }
  const std::vector<double> flat_points = flattened(points_m);
  const std::string points_xml =
      arrays.add("Float64", "Points", 3, std::span<const double>(flat_points));
  const std::string connectivity_xml =
      arrays.add("Int64", "connectivity", 1, std::span<const std::int64_t>(connectivity));
  const std::string offsets_xml =
      arrays.add("Int64", "offsets", 1, std::span<const std::int64_t>(offsets));

  const std::size_t cells = offsets.size();
  const std::size_t verts = kind == CellKind::verts ? cells : 0;
  const std::size_t polys = kind == CellKind::polys ? cells : 0;
  const std::string_view cell_tag = kind == CellKind::verts ? "Verts" : "Polys";

  std::string out = fmt::format(
      "<?xml version=\"1.0\"?>\n"
      "<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"{}\" header_type=\"UInt64\">\n"
      "  <PolyData>\n"
      "    <Piece NumberOfPoints=\"{}\" NumberOfVerts=\"{}\" NumberOfLines=\"0\" "
      "NumberOfStrips=\"0\" NumberOfPolys=\"{}\">\n",
      kByteOrder, points_m.size(), verts, polys);
  out += point_data;
  out += "      <Points>\n        " + points_xml + "      </Points>\n";
  out += fmt::format("      <{0}>\n        {1}        {2}      </{0}>\n", cell_tag,
                     connectivity_xml, offsets_xml);
  out += "    </Piece>\n  </PolyData>\n  <AppendedData encoding=\"raw\">\n   _";
  out += arrays.block();
  out += "\n  </AppendedData>\n</VTKFile>\n";
  write_file_atomic(path, out);
}

}  // namespace

void write_vtu(const std::filesystem::path& path, std::span<const Vec3> points_m,
               const UnstructuredCells& cells, const std::vector<ScalarArray>& point_scalars,
               const std::vector<VectorArray>& point_vectors,
               const std::vector<ScalarArray>& cell_scalars,
               const std::vector<TensorArray>& cell_tensors) {
  const std::size_t n_cells = cells.offsets.size();
  if (cells.types.size() != n_cells)
    throw Error(
        fmt::format("{}: {} cell types for {} cells", path.string(), cells.types.size(), n_cells));
  for (std::int64_t node : cells.connectivity)
    if (node < 0 || static_cast<std::size_t>(node) >= points_m.size())
      throw Error(fmt::format("{}: a cell refers to node {}, but there are {} nodes", path.string(),
                              node, points_m.size()));
  AppendedArrays arrays;
  const std::string point_data =
      point_data_xml(path, points_m.size(), point_scalars, point_vectors, arrays);
  std::string cell_data = "      <CellData>\n";
  for (const auto& a : cell_scalars) {
    check_array(path, a.name, a.values.size(), n_cells);
    cell_data += "        " + arrays.add("Float64", a.name, 1, a.values);
  }
  for (const auto& a : cell_tensors) {
    check_array(path, a.name, a.values.size(), n_cells);
    std::vector<double> flat;
    flat.reserve(9 * a.values.size());
    for (const Mat3& m : a.values)
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) flat.push_back(m(i, j));
    cell_data += "        " + arrays.add("Float64", a.name, 9, std::span<const double>(flat));
  }
  cell_data += "      </CellData>\n";
  const std::vector<double> flat_points = flattened(points_m);
  const std::string points_xml =
      arrays.add("Float64", "Points", 3, std::span<const double>(flat_points));
  const std::string connectivity_xml =
      arrays.add("Int64", "connectivity", 1, std::span<const std::int64_t>(cells.connectivity));
  const std::string offsets_xml =
      arrays.add("Int64", "offsets", 1, std::span<const std::int64_t>(cells.offsets));
  const std::string types_xml =
      arrays.add("UInt8", "types", 1, std::span<const std::uint8_t>(cells.types));
  std::string out = fmt::format(
      "<?xml version=\"1.0\"?>\n"
      "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"{}\" "
      "header_type=\"UInt64\">\n"
      "  <UnstructuredGrid>\n"
      "    <Piece NumberOfPoints=\"{}\" NumberOfCells=\"{}\">\n",
      kByteOrder, points_m.size(), n_cells);
  out += point_data + cell_data;
  out += "      <Points>\n        " + points_xml + "      </Points>\n";
  out += "      <Cells>\n        " + connectivity_xml + "        " + offsets_xml + "        " +
         types_xml + "      </Cells>\n";
  out += "    </Piece>\n  </UnstructuredGrid>\n  <AppendedData encoding=\"raw\">\n   _";
  out += arrays.block();
  out += "\n  </AppendedData>\n</VTKFile>\n";
  write_file_atomic(path, out);
}

void write_vtp_points(const std::filesystem::path& path, std::span<const Vec3> positions_m,
                      const std::vector<ScalarArray>& scalars,
                      const std::vector<VectorArray>& vectors) {
  std::vector<std::int64_t> connectivity(positions_m.size());
  std::vector<std::int64_t> offsets(positions_m.size());
  for (std::size_t i = 0; i < positions_m.size(); ++i) {
    connectivity[i] = static_cast<std::int64_t>(i);
    offsets[i] = static_cast<std::int64_t>(i + 1);
  }
  write_polydata(path, positions_m, scalars, vectors, CellKind::verts, connectivity, offsets);
}

void write_vtp_surface(const std::filesystem::path& path, std::span<const Vec3> nodes_m,
                       std::span<const geometry::Triangle> triangles,
                       const std::vector<ScalarArray>& scalars,
                       const std::vector<VectorArray>& vectors,
                       const std::vector<ScalarArray>& cell_scalars) {
  constexpr std::size_t kCorners = 3;
  std::vector<std::int64_t> connectivity;
  connectivity.reserve(kCorners * triangles.size());
  std::vector<std::int64_t> offsets;
  offsets.reserve(triangles.size());
  for (std::size_t t = 0; t < triangles.size(); ++t) {
    for (const Index node : triangles[t]) {
      if (node < 0 || static_cast<std::size_t>(node) >= nodes_m.size()) {
        throw Error(fmt::format("{}: triangle {} refers to node {}, but there are {} nodes",
                                path.string(), t, node, nodes_m.size()));
      }
      connectivity.push_back(node);
    }
    offsets.push_back(static_cast<std::int64_t>(connectivity.size()));
  }
  write_polydata(path, nodes_m, scalars, vectors, CellKind::polys, connectivity, offsets,
                 cell_scalars);
}

void write_vtp_surface(const std::filesystem::path& path, const geometry::Surface& surface) {
  std::vector<VectorArray> vectors;
  if (!surface.velocities_m_s.empty()) vectors.push_back({"velocity_m_s", surface.velocities_m_s});
  if (!surface.forces_N.empty()) vectors.push_back({"force_N", surface.forces_N});
  write_vtp_surface(path, surface.nodes_m, surface.triangles, {}, vectors);
}

PvdSeries::PvdSeries(std::filesystem::path pvd_path, std::vector<PvdEntry> entries)
    : path_(std::move(pvd_path)), entries_(std::move(entries)) {}

void PvdSeries::add(double time_s, const std::filesystem::path& file, const std::string& part) {
  if (!std::isfinite(time_s)) {
    throw Error(fmt::format("{}: frame {} has time {}", path_.string(), file.string(), time_s));
  }
  if (file.empty() || part.empty()) {
    throw Error(fmt::format("{}: a frame needs a file name and a part name", path_.string()));
  }
  std::filesystem::path relative = file;
  if (file.is_absolute()) {
    relative = file.lexically_relative(std::filesystem::absolute(path_).parent_path());
  }
  entries_.push_back({time_s, relative.generic_string(), part});
  write();
}

void PvdSeries::write() const {
  std::vector<std::string> parts;  // part index = order of first appearance
  std::string out = fmt::format(
      "<?xml version=\"1.0\"?>\n"
      "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"{}\">\n"
      "  <Collection>\n",
      kByteOrder);
  for (const PvdEntry& e : entries_) {
    std::size_t index = 0;
    while (index < parts.size() && parts[index] != e.part) ++index;
    if (index == parts.size()) parts.push_back(e.part);
    out += fmt::format(
        "    <DataSet timestep=\"{}\" group=\"\" part=\"{}\" name=\"{}\" file=\"{}\"/>\n", e.time_s,
        index, xml_escaped(e.part), xml_escaped(e.file));
  }
  out += "  </Collection>\n</VTKFile>\n";
  write_file_atomic(path_, out);
}

}  // namespace millsim::io
