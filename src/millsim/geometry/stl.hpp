// STL import and export: reading liner and lifter geometry from CAD (binary or ASCII STL, welded
// into a shared-node TriangleMesh) and writing meshes out for other codes such as LIGGGHTS.
#pragma once

#include <cstddef>
#include <filesystem>
#include <iosfwd>
#include <string_view>

#include "millsim/geometry/surface.hpp"

namespace millsim::geometry {

// Files claiming more triangles than this are rejected as corrupt rather than read.
inline constexpr std::size_t kMaxStlTriangles = 50'000'000;

// Reads a binary or ASCII STL file. The format is told from the content: a file whose size is
// exactly 84 + 50 n bytes for the n in its header is binary (even if it starts with "solid")
// unless its first bytes are plain text starting with "solid". Coordinates are multiplied by
// scale_to_m (e.g. 1e-3 for a CAD file in millimetres), then nodes closer than weld_tolerance_m
// are merged so that neighbouring triangles share node indices. Zero-area triangles are dropped
// with a warning. The stored facet normals are ignored, the vertex order defines the orientation
// (a warning is logged when most of them disagree with it). The mesh is named after the file stem.
// Throws millsim::Error naming the file for: a missing or unreadable file, an empty file, a binary
// file whose size does not match its triangle count, an ASCII syntax error (with the line number),
// non-finite coordinates, no triangles, or more than kMaxStlTriangles triangles.
TriangleMesh read_stl(const std::filesystem::path& path, double scale_to_m = 1.0,
                      double weld_tolerance_m = 1e-9);

// Reads an STL held in a seekable stream, from its beginning to its end, exactly as read_stl of
// a file; `source` names it in error messages and its stem names the mesh (e.g. "liner.stl").
// The entry point for in-memory data (the fuzz tests feed bytes through std::istringstream).
TriangleMesh read_stl(std::istream& in, std::string_view source, double scale_to_m = 1.0,
                      double weld_tolerance_m = 1e-9);

// Writes a binary STL (little-endian, float coordinates, header not starting with "solid").
// Throws millsim::Error if the file cannot be written or the mesh is invalid.
void write_stl_binary(const TriangleMesh& mesh, const std::filesystem::path& path);

// Writes an ASCII STL with coordinates in shortest round-trip decimal form, the format LIGGGHTS
// reads with `fix mesh/surface file`. Throws millsim::Error like write_stl_binary.
void write_stl_ascii(const TriangleMesh& mesh, const std::filesystem::path& path);

}  // namespace millsim::geometry
