// ParaView output: VTK XML PolyData (.vtp) for balls, pulp particles and surfaces, UnstructuredGrid
// (.vtu) for the FE structure, and the .pvd
// collection that strings the frames of a run into one time series.
//
// Format: VTK XML version 1.0, data "appended" as raw binary after the XML (each array preceded by
// its byte count as UInt64, header_type="UInt64"), host byte order. This is the format VTK's own
// writers produce by default (less compression): compact, exact (Float64) and read by every
// ParaView since 5.0. Every file is written to a temp file and renamed (io/files.hpp).
#pragma once

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <type_traits>
#include <vector>

#include "millsim/core/types.hpp"
#include "millsim/geometry/surface.hpp"

namespace millsim::io {

// A named per-point array; the span must outlive the write call. Names should carry units
// ("radius_m", "velocity_m_s").
struct ScalarArray {
  std::string name;
  std::span<const double> values;
};
struct VectorArray {
  std::string name;
  std::span<const Vec3> values;
};

// Points with one vertex cell each (what ParaView's Point Gaussian / Glyph filters need).
void write_vtp_points(const std::filesystem::path& path, std::span<const Vec3> positions_m,
                      const std::vector<ScalarArray>& scalars = {},
                      const std::vector<VectorArray>& vectors = {});

// A triangulated surface with per-node arrays.
void write_vtp_surface(const std::filesystem::path& path, std::span<const Vec3> nodes_m,
                       std::span<const geometry::Triangle> triangles,
                       const std::vector<ScalarArray>& scalars = {},
                       const std::vector<VectorArray>& vectors = {},
                       const std::vector<ScalarArray>& cell_scalars = {});

// A Surface with its node velocities ("velocity_m_s") and coupling forces ("force_N") where those
// arrays are filled.
void write_vtp_surface(const std::filesystem::path& path, const geometry::Surface& surface);

// A named per-cell tensor array (3 x 3, row-major in the file: ParaView shows its components
// and invariants).
struct TensorArray {
  std::string name;
  std::span<const Mat3> values;
};

// Cells of an unstructured grid: VTK_HEXAHEDRON (12, 8 nodes) and VTK_TETRA (10, 4 nodes), node
// order as in fem::Hex8 / fem::Tet4 (the VTK order).
struct UnstructuredCells {
  std::vector<std::int64_t> connectivity;
  std::vector<std::int64_t> offsets;  // end of each cell in connectivity
  std::vector<std::uint8_t> types;
};
inline constexpr std::uint8_t kVtkTetra = 10;
inline constexpr std::uint8_t kVtkHexahedron = 12;

// A VTK XML UnstructuredGrid (.vtu) with per-point and per-cell arrays (the FE structure).
void write_vtu(const std::filesystem::path& path, std::span<const Vec3> points_m,
               const UnstructuredCells& cells, const std::vector<ScalarArray>& point_scalars,
               const std::vector<VectorArray>& point_vectors,
               const std::vector<ScalarArray>& cell_scalars,
               const std::vector<TensorArray>& cell_tensors);

struct PvdEntry {
  double time_s;
  std::string file;  // relative to the folder of the .pvd file
  std::string part;  // e.g. "balls", "pulp", "structure": one block per part in ParaView
};

// The member list of a PVD series entry for checkpoints (io/archive.hpp).
template <class A, class S>
requires std::is_same_v<std::remove_const_t<S>, PvdEntry>
void members(A& a, S& e) {
  a.field("time_s", e.time_s);
  a.field("file", e.file);
  a.field("part", e.part);
}

// The series.pvd of a run. Every add() rewrites the whole file atomically, so the series on disk is
// always complete and lists only frames that were fully written.
class PvdSeries {
 public:
  // entries: frames already written (to continue a restarted run).
  explicit PvdSeries(std::filesystem::path pvd_path, std::vector<PvdEntry> entries = {});

  // Registers a frame written at file (relative to the .pvd's folder, or an absolute path inside
  // it) and rewrites the .pvd.
  void add(double time_s, const std::filesystem::path& file, const std::string& part);
  void write() const;

  const std::filesystem::path& path() const { return path_; }
  const std::vector<PvdEntry>& entries() const { return entries_; }

 private:
  std::filesystem::path path_;
  std::vector<PvdEntry> entries_;
};

}  // namespace millsim::io
