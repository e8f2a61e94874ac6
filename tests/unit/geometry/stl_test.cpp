// STL reading and writing: round trips, format detection, welding, and clear errors (never a
// crash) on broken or hostile files.
#include "millsim/geometry/stl.hpp"

#include <gtest/gtest.h>
#include <spdlog/spdlog.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "mesh_checks.hpp"
#include "millsim/geometry/mesh_ops.hpp"
#include "millsim/geometry/mill_geometry.hpp"

namespace millsim::geometry {
namespace {

namespace fs = std::filesystem;
using testing::expect_error;
using testing::summarise_edges;

class StlTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / (std::string("millsim_stl_") + info->name() + "_" +
                                        std::to_string(std::random_device{}()));
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }

  fs::path write_file(const std::string& name, const std::string& bytes) const {
    const fs::path path = dir_ / name;
    std::ofstream out(path, std::ios::binary);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    return path;
  }

  static std::string read_file(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  }

  fs::path dir_;
};

MillMeshes lab_mill() {
  DrumSpec spec;
  spec.inner_diameter_m = 0.3;
  spec.length_m = 0.2;
  spec.max_facet_angle_deg = 5.0;
  spec.lifters = {.count = 6,
                  .profile = LifterProfile::trapezoidal,
                  .height_m = 0.02,
                  .width_m = 0.03,
                  .face_angle_deg = 15.0,
                  .first_angle_deg = 10.0};
  return build_drum(spec);
}

// Same triangles, corner by corner and in order, within a coordinate tolerance.
void expect_same_triangles(const TriangleMesh& a, const TriangleMesh& b, double tolerance_m) {
  ASSERT_EQ(a.triangles.size(), b.triangles.size());
  for (std::size_t t = 0; t < a.triangles.size(); ++t) {
    for (int c = 0; c < 3; ++c) {
      const Vec3& pa = a.nodes_m[a.triangles[t][c]];
      const Vec3& pb = b.nodes_m[b.triangles[t][c]];
      ASSERT_LE((pa - pb).cwiseAbs().maxCoeff(), tolerance_m)
          << "triangle " << t << " corner " << c;
    }
  }
}

// Little-endian binary STL from raw floats (12 per triangle), with a chosen header and count.
std::string binary_stl(const std::string& header, std::uint32_t count,
                       const std::vector<float>& floats) {
  std::string bytes(80, '\0');
  std::copy_n(header.begin(), std::min<std::size_t>(header.size(), 80), bytes.begin());
  for (int b = 0; b < 4; ++b) bytes.push_back(static_cast<char>((count >> (8 * b)) & 0xffU));
  for (std::size_t f = 0; f < floats.size(); ++f) {
    const auto u = std::bit_cast<std::uint32_t>(floats[f]);
    for (int b = 0; b < 4; ++b) bytes.push_back(static_cast<char>((u >> (8 * b)) & 0xffU));
    if (f % 12 == 11) bytes.append(2, '\0');
  }
  return bytes;
}

// Two triangles of the unit square in the z = 0 plane, normal +z, sharing the diagonal.
const char* const kSquareAscii =
    "solid square\n"
    "  facet normal 0 0 1\n"
    "    outer loop\n"
    "      vertex 0 0 0\n"
    "      vertex 1000 0 0\n"
    "      vertex 1000 1000 0\n"
    "    endloop\n"
    "  endfacet\n"
    "  facet normal 0 0 1\n"
    "    outer loop\n"
    "      vertex 0 0 0\n"
    "      vertex 1000 1000 0\n"
    "      vertex 0 1000 0\n"
    "    endloop\n"
    "  endfacet\n"
    "endsolid square\n";

// ---------------------------------------------------------------------------------------------
// Round trips

TEST_F(StlTest, BinaryRoundTripRestoresSharedNodes) {
  const MillMeshes mill = lab_mill();
  for (const TriangleMesh* mesh : {&mill.shell, &mill.lifters, &mill.end_walls}) {
    const fs::path path = dir_ / (mesh->name + ".stl");
    write_stl_binary(*mesh, path);
    EXPECT_EQ(fs::file_size(path), 84 + 50 * mesh->triangles.size());
    EXPECT_NE(read_file(path).substr(0, 5), "solid");
    const TriangleMesh back = read_stl(path);
    EXPECT_EQ(back.name, mesh->name);
    // Welding gives back exactly the shared nodes of the original.
    EXPECT_EQ(back.nodes_m.size(), mesh->nodes_m.size());
    expect_same_triangles(*mesh, back, 1e-7);  // float32 rounding of coordinates < 0.2 m
    const auto edges = summarise_edges(back);
    const auto original = summarise_edges(*mesh);
    EXPECT_EQ(edges.interior, original.interior);
    EXPECT_EQ(edges.boundary, original.boundary);
  }
}

TEST_F(StlTest, AsciiRoundTripIsExact) {
  const MillMeshes mill = lab_mill();
  for (const TriangleMesh* mesh : {&mill.shell, &mill.lifters, &mill.end_walls}) {
    const fs::path path = dir_ / (mesh->name + ".stl");
    write_stl_ascii(*mesh, path);
    EXPECT_EQ(read_file(path).substr(0, 6 + mesh->name.size()), "solid " + mesh->name);
    const TriangleMesh back = read_stl(path, 1.0, 0.0);
    EXPECT_EQ(back.nodes_m.size(), mesh->nodes_m.size());
    expect_same_triangles(*mesh, back, 0.0);
  }
}

TEST_F(StlTest, ScalesMillimetresAndWeldsTheSharedDiagonal) {
  const TriangleMesh mesh = read_stl(write_file("square.stl", kSquareAscii), 1e-3);
  ASSERT_EQ(mesh.triangles.size(), 2U);
  EXPECT_EQ(mesh.nodes_m.size(), 4U);
  EXPECT_NEAR(surface_area_m2(mesh), 1.0, 1e-15);
  for (const Triangle& t : mesh.triangles) EXPECT_GT(area_vector_m2(mesh, t).z(), 0.0);
  EXPECT_EQ(summarise_edges(mesh).interior, 1);
}

TEST_F(StlTest, AcceptsUpperCaseCrLfAndMissingEndsolid) {
  std::string text;
  for (const char c : std::string(kSquareAscii)) {
    if (c == '\n') {
      text += "\r\n";
    } else {
      text += static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    }
  }
  text = text.substr(0, text.find("ENDSOLID"));
  const TriangleMesh mesh = read_stl(write_file("upper.stl", text), 1e-3);
  EXPECT_EQ(mesh.triangles.size(), 2U);
  EXPECT_EQ(mesh.nodes_m.size(), 4U);
}

TEST_F(StlTest, BinaryWhoseHeaderStartsWithSolidIsReadAsBinary) {
  const std::vector<float> floats = {0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0};
  const fs::path path = write_file("tricky.stl", binary_stl("solid exported by CAD", 1, floats));
  const TriangleMesh mesh = read_stl(path);
  ASSERT_EQ(mesh.triangles.size(), 1U);
  EXPECT_NEAR(surface_area_m2(mesh), 0.5, 1e-15);
}

// The in-memory entry point (used by the fuzz tests) reads exactly what the file reader reads,
// ASCII and binary, and names its source in errors.
TEST_F(StlTest, StreamReaderMatchesTheFileReader) {
  const std::vector<float> floats = {0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0};
  for (const std::string& bytes :
       {std::string(kSquareAscii), binary_stl("solid exported by CAD", 1, floats)}) {
    const TriangleMesh from_file = read_stl(write_file("same.stl", bytes), 1e-3);
    std::istringstream in(bytes);
    const TriangleMesh from_stream = read_stl(in, "memory/same.stl", 1e-3);
    EXPECT_EQ(from_stream.name, "same");
    EXPECT_EQ(from_stream.nodes_m.size(), from_file.nodes_m.size());
    expect_same_triangles(from_file, from_stream, 0.0);
  }
  std::istringstream empty{std::string()};
  expect_error([&] { read_stl(empty, "memory/empty.stl"); }, "memory/empty.stl", "empty");
  std::istringstream cut(binary_stl("x", 2, floats));
  expect_error([&] { read_stl(cut, "memory/cut.stl"); }, "memory/cut.stl", "truncated");
}

TEST_F(StlTest, WeldToleranceMergesNearlyCoincidentCorners) {
  // Second triangle's copy of the shared corner is off by 1e-10 m.
  const std::string text =
      "solid s\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 1 1 0\n"
      "endloop\nendfacet\nfacet normal 0 0 1\nouter loop\nvertex 1e-10 0 0\nvertex 1 1 0\n"
      "vertex 0 1 0\nendloop\nendfacet\nendsolid s\n";
  const fs::path path = write_file("near.stl", text);
  EXPECT_EQ(read_stl(path).nodes_m.size(), 4U);
  EXPECT_EQ(read_stl(path, 1.0, 0.0).nodes_m.size(), 5U);
}

TEST_F(StlTest, DropsZeroAreaTrianglesAndTheirNodes) {
  const std::vector<float> floats = {0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0,   // good
                                     0, 0, 0, 5, 5, 5, 6, 6, 6, 7, 7, 7,   // collinear corners
                                     0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0};  // repeated corner
  const TriangleMesh mesh = read_stl(write_file("degenerate.stl", binary_stl("x", 3, floats)));
  EXPECT_EQ(mesh.triangles.size(), 1U);
  EXPECT_EQ(mesh.nodes_m.size(), 3U);
}

// ---------------------------------------------------------------------------------------------
// Errors

TEST_F(StlTest, MissingEmptyAndDirectory) {
  const fs::path missing = dir_ / "no_such_file.stl";
  expect_error([&] { read_stl(missing); }, "no_such_file.stl", "not found");
  const fs::path empty = write_file("empty.stl", "");
  expect_error([&] { read_stl(empty); }, "empty.stl", "empty");
  expect_error([&] { read_stl(dir_); }, "directory");
  expect_error([&] { read_stl(empty, 0.0); }, "scale");
  expect_error([&] { read_stl(empty, 1.0, -1.0); }, "weld tolerance");
}

TEST_F(StlTest, TruncatedBinary) {
  const MillMeshes mill = lab_mill();
  const fs::path path = dir_ / "shell.stl";
  write_stl_binary(mill.shell, path);
  const std::string bytes = read_file(path);
  const fs::path cut = write_file("cut.stl", bytes.substr(0, bytes.size() - 30));
  expect_error([&] { read_stl(cut); }, "cut.stl", "truncated",
               std::to_string(mill.shell.triangles.size()) + " triangles");
  const fs::path longer = write_file("long.stl", bytes + "junk");
  expect_error([&] { read_stl(longer); }, "long.stl", "bytes");
  const fs::path tiny = write_file("tiny.stl", bytes.substr(0, 40));
  expect_error([&] { read_stl(tiny); }, "tiny.stl", "too short");
}

TEST_F(StlTest, AbsurdTriangleCountIsRejectedBeforeAllocating) {
  const fs::path path = write_file("huge.stl", binary_stl("x", 0xffffffffU, {0, 0, 1}));
  expect_error([&] { read_stl(path); }, "huge.stl", "4294967295", "limit");
  const fs::path none = write_file("none.stl", binary_stl("x", 0, {}));
  expect_error([&] { read_stl(none); }, "none.stl", "no triangles");
}

TEST_F(StlTest, AsciiSyntaxErrorsGiveTheLine) {
  std::string text = kSquareAscii;
  text.replace(text.find("vertex 1000 0 0"), 15, "vertex 1000 zero 0");  // line 5
  expect_error([&] { read_stl(write_file("bad_number.stl", text)); }, "bad_number.stl", "line 5",
               "'zero'");
  expect_error([&] { read_stl(write_file("garbage.stl", "solid x\nhello world\n")); }, "line 2",
               "'hello'");
  std::string four = kSquareAscii;
  four.insert(four.find("    endloop"), "      vertex 1 2 3\n");
  expect_error([&] { read_stl(write_file("quad.stl", four)); }, "line 7", "more than 3");
  const std::string whole = kSquareAscii;
  const std::string cut = whole.substr(0, whole.find("      vertex 1000 1000 0"));
  expect_error([&] { read_stl(write_file("cut.stl", cut)); }, "ends inside a facet");
  expect_error([&] { read_stl(write_file("empty_solid.stl", "solid a\nendsolid a\n")); },
               "no triangles");
}

TEST_F(StlTest, NonFiniteCoordinates) {
  std::string text = kSquareAscii;
  text.replace(text.find("vertex 0 1000 0"), 15, "vertex 0 nan 0");  // line 13
  expect_error([&] { read_stl(write_file("nan.stl", text)); }, "nan.stl", "line 13", "finite");
  const std::vector<float> floats = {0, 0, 1, 0, 0, 0, 1, 0, 0, 0, std::nanf(""), 0};
  expect_error([&] { read_stl(write_file("nan_bin.stl", binary_stl("x", 1, floats))); },
               "nan_bin.stl", "triangle 0", "non-finite");
  // Finite in the file, but not once scaled.
  std::string big = kSquareAscii;
  big.replace(big.find("vertex 0 1000 0"), 15, "vertex 0 1e308 0");
  expect_error([&] { read_stl(write_file("big.stl", big), 1e3); }, "finite");
}

TEST_F(StlTest, GarbageNeverCrashes) {
  // Random bytes, random text after "solid", and valid files with random bytes overwritten must
  // read or throw millsim::Error, nothing else.
  std::mt19937 rng(12345);
  std::uniform_int_distribution<int> byte(0, 255);
  const MillMeshes mill = lab_mill();
  write_stl_ascii(mill.lifters, dir_ / "a.stl");
  write_stl_binary(mill.lifters, dir_ / "b.stl");
  const std::string ascii = read_file(dir_ / "a.stl");
  const std::string binary = read_file(dir_ / "b.stl");
  const char* const words[] = {"solid",  "facet",   "normal",   "outer",    "loop",
                               "vertex", "endloop", "endfacet", "endsolid", "1",
                               "-2.5e3", "nan",     "\n"};
  int thrown = 0;
  const auto log_level = spdlog::get_level();
  spdlog::set_level(spdlog::level::err);  // mutated files log many warnings
  for (int trial = 0; trial < 300; ++trial) {
    std::string bytes;
    switch (trial % 4) {
      case 0:
        for (int i = 0, n = byte(rng) * 4; i < n; ++i)
          bytes.push_back(static_cast<char>(byte(rng)));
        break;
      case 1:
        bytes = "solid ";
        for (int i = 0; i < 200; ++i) bytes += std::string(words[byte(rng) % 13]) + " ";
        break;
      case 2:
        bytes = ascii;
        for (int i = 0; i < 5; ++i)
          bytes[byte(rng) * bytes.size() / 256] = static_cast<char>(byte(rng));
        break;
      default:
        bytes = binary;
        for (int i = 0; i < 5; ++i)
          bytes[byte(rng) * bytes.size() / 256] = static_cast<char>(byte(rng));
        break;
    }
    const fs::path path = write_file("fuzz.stl", bytes);
    try {
      const TriangleMesh mesh = read_stl(path);
      validate(mesh);
    } catch (const Error&) {
      ++thrown;
    }
  }
  spdlog::set_level(log_level);
  EXPECT_GT(thrown, 100);
}

TEST_F(StlTest, WritingAnInvalidMeshOrToANonexistentFolderFails) {
  TriangleMesh broken;
  broken.name = "broken";
  broken.nodes_m = {Vec3::Zero(), Vec3::UnitX()};
  broken.triangles = {{0, 1, 2}};
  expect_error([&] { write_stl_binary(broken, dir_ / "broken.stl"); }, "node 2");
  const MillMeshes mill = lab_mill();
  expect_error([&] { write_stl_ascii(mill.shell, dir_ / "no_dir" / "x.stl"); }, "x.stl", "writing");
}

}  // namespace
}  // namespace millsim::geometry
