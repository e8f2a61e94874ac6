// VTP and PVD writers: the files are parsed back here (XML structure, counts, and the appended raw
// binary decoded) and compared with the input bit for bit.
#include "millsim/io/vtk.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <map>
#include <regex>
#include <string>
#include <vector>

#include "millsim/core/error.hpp"
#include "millsim/io/files.hpp"
#include "test_folder.hpp"

namespace {

using millsim::Vec3;
using millsim::io::PvdEntry;
using millsim::io::PvdSeries;
using millsim::io::read_file;
using millsim::io::ScalarArray;
using millsim::io::VectorArray;
using Attributes = std::map<std::string, std::string>;

struct Tag {
  std::string name;
  Attributes attributes;
  std::string section;  // the enclosing PointData / Points / Verts / Polys element, if any
};

// The XML part of a .vtp (everything before the appended block), split into opening tags.
std::vector<Tag> tags_of(const std::string& xml) {
  static const std::regex tag_re(R"(<([A-Za-z]+)((?:\s+[A-Za-z_]+="[^"]*")*)\s*/?>)");
  static const std::regex attr_re(R"re(([A-Za-z_]+)="([^"]*)")re");
  static const std::regex close_re(R"(</([A-Za-z]+)>)");
  std::vector<Tag> tags;
  std::string section;
  std::regex any_re(R"(<[^>]*>)");
  for (auto it = std::sregex_iterator(xml.begin(), xml.end(), any_re); it != std::sregex_iterator();
       ++it) {
    const std::string text = it->str();
    std::smatch m;
    if (std::regex_match(text, m, close_re)) {
      if (m[1] == section) section.clear();
      continue;
    }
    if (!std::regex_match(text, m, tag_re)) continue;  // the <?xml ...?> declaration
    Tag tag{m[1], {}, section};
    const std::string attrs = m[2];
    for (auto a = std::sregex_iterator(attrs.begin(), attrs.end(), attr_re);
         a != std::sregex_iterator(); ++a) {
      tag.attributes[(*a)[1]] = (*a)[2];
    }
    if (tag.name == "PointData" || tag.name == "Points" || tag.name == "Verts" ||
        tag.name == "Polys") {
      section = tag.name;
    }
    tags.push_back(tag);
  }
  return tags;
}

struct Vtp {
  std::vector<Tag> tags;
  std::string appended;  // the bytes after '_' up to the closing text

  const Tag& first(const std::string& name) const {
    for (const auto& t : tags) {
      if (t.name == name) return t;
    }
    throw std::runtime_error("no tag " + name);
  }
  const Tag& array(const std::string& section, const std::string& name) const {
    for (const auto& t : tags) {
      if (t.name == "DataArray" && t.section == section && t.attributes.at("Name") == name)
        return t;
    }
    throw std::runtime_error("no array " + name + " in " + section);
  }
  // Decodes an appended array: a UInt64 byte count at `offset`, then the values.
  template <typename T>
  std::vector<T> values(const Tag& array_tag) const {
    const std::size_t offset = std::stoull(array_tag.attributes.at("offset"));
    std::uint64_t bytes = 0;
    EXPECT_LE(offset + sizeof bytes, appended.size());
    std::memcpy(&bytes, appended.data() + offset, sizeof bytes);
    EXPECT_EQ(bytes % sizeof(T), 0u);
    EXPECT_LE(offset + sizeof bytes + bytes, appended.size());
    std::vector<T> out(bytes / sizeof(T));
    // An empty vector's data() may be null: memcpy with null is undefined even for 0 bytes.
    if (bytes > 0) std::memcpy(out.data(), appended.data() + offset + sizeof bytes, bytes);
    return out;
  }
};

const std::string kAppendedOpen = "<AppendedData encoding=\"raw\">";
const std::string kTail = "\n  </AppendedData>\n</VTKFile>\n";

Vtp parse_vtp(const std::filesystem::path& path) {
  const std::string bytes = read_file(path);
  const std::size_t open = bytes.find(kAppendedOpen);
  EXPECT_NE(open, std::string::npos);
  const std::size_t underscore = bytes.find('_', open + kAppendedOpen.size());
  EXPECT_NE(underscore, std::string::npos);
  EXPECT_TRUE(bytes.size() >= kTail.size() && bytes.ends_with(kTail))
      << "file does not end properly";
  Vtp vtp;
  vtp.tags = tags_of(bytes.substr(0, underscore));
  vtp.appended = bytes.substr(underscore + 1, bytes.size() - underscore - 1 - kTail.size());
  return vtp;
}

std::vector<double> flat(const std::vector<Vec3>& v) {
  std::vector<double> out;
  for (const auto& p : v) out.insert(out.end(), {p.x(), p.y(), p.z()});
  return out;
}

// The appended block holds exactly the arrays the XML names, back to back.
void expect_block_fully_used(const Vtp& vtp) {
  std::size_t total = 0;
  for (const auto& t : vtp.tags) {
    if (t.name != "DataArray") continue;
    std::uint64_t bytes = 0;
    std::memcpy(&bytes, vtp.appended.data() + std::stoull(t.attributes.at("offset")), sizeof bytes);
    total += sizeof bytes + bytes;
  }
  EXPECT_EQ(total, vtp.appended.size());
}

class VtkTest : public millsim::io::testing::TestFolder {};

TEST_F(VtkTest, PointsFileDecodesToTheInput) {
  const std::vector<Vec3> positions = {{0.1, -0.2, 0.3}, {1.0 / 3.0, 2e-300, -7.5}, {0, 0, 1e10}};
  const std::vector<double> radii = {0.01, 0.0125, 1.0 / 7.0};
  const std::vector<Vec3> velocities = {{1, 2, 3}, {-4, 5.5, 6}, {7, 8, -9.25}};
  const auto path = file("balls_000001.vtp");
  millsim::io::write_vtp_points(path, positions, {{"radius_m", radii}},
                                {{"velocity_m_s", velocities}});
  EXPECT_EQ(listing(), std::vector<std::string>{"balls_000001.vtp"});

  const Vtp vtp = parse_vtp(path);
  const Tag& root = vtp.first("VTKFile");
  EXPECT_EQ(root.attributes.at("type"), "PolyData");
  EXPECT_EQ(root.attributes.at("header_type"), "UInt64");
  EXPECT_EQ(root.attributes.at("byte_order"),
            std::endian::native == std::endian::little ? "LittleEndian" : "BigEndian");
  const Tag& piece = vtp.first("Piece");
  EXPECT_EQ(piece.attributes.at("NumberOfPoints"), "3");
  EXPECT_EQ(piece.attributes.at("NumberOfVerts"), "3");
  EXPECT_EQ(piece.attributes.at("NumberOfPolys"), "0");

  const Tag& radius = vtp.array("PointData", "radius_m");
  EXPECT_EQ(radius.attributes.at("type"), "Float64");
  EXPECT_EQ(radius.attributes.at("NumberOfComponents"), "1");
  EXPECT_EQ(vtp.values<double>(radius), radii);
  const Tag& velocity = vtp.array("PointData", "velocity_m_s");
  EXPECT_EQ(velocity.attributes.at("NumberOfComponents"), "3");
  EXPECT_EQ(vtp.values<double>(velocity), flat(velocities));
  const Tag& points = vtp.array("Points", "Points");
  EXPECT_EQ(points.attributes.at("NumberOfComponents"), "3");
  EXPECT_EQ(vtp.values<double>(points), flat(positions));
  EXPECT_EQ(vtp.values<std::int64_t>(vtp.array("Verts", "connectivity")),
            (std::vector<std::int64_t>{0, 1, 2}));
  EXPECT_EQ(vtp.values<std::int64_t>(vtp.array("Verts", "offsets")),
            (std::vector<std::int64_t>{1, 2, 3}));
  expect_block_fully_used(vtp);
}

TEST_F(VtkTest, EmptyPointSetIsAValidFile) {
  const auto path = file("empty.vtp");
  millsim::io::write_vtp_points(path, std::vector<Vec3>{});
  const Vtp vtp = parse_vtp(path);
  EXPECT_EQ(vtp.first("Piece").attributes.at("NumberOfPoints"), "0");
  EXPECT_TRUE(vtp.values<double>(vtp.array("Points", "Points")).empty());
  expect_block_fully_used(vtp);
}

TEST_F(VtkTest, SurfaceFileDecodesToTheInput) {
  millsim::geometry::Surface s;
  s.name = "shell";
  s.nodes_m = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0.5}};
  s.velocities_m_s = {{0, 1, 0}, {0, 2, 0}, {0, 3, 0}, {0, 4, 0}};
  s.forces_N = {{1, 0, 0}, {2, 0, 0}, {3, 0, 0}, {4.25, 0, 0}};
  s.triangles = {{0, 1, 2}, {1, 3, 2}};
  const auto path = file("shell.vtp");
  millsim::io::write_vtp_surface(path, s);

  const Vtp vtp = parse_vtp(path);
  const Tag& piece = vtp.first("Piece");
  EXPECT_EQ(piece.attributes.at("NumberOfPoints"), "4");
  EXPECT_EQ(piece.attributes.at("NumberOfPolys"), "2");
  EXPECT_EQ(piece.attributes.at("NumberOfVerts"), "0");
  EXPECT_EQ(vtp.values<double>(vtp.array("Points", "Points")), flat(s.nodes_m));
  EXPECT_EQ(vtp.values<double>(vtp.array("PointData", "velocity_m_s")), flat(s.velocities_m_s));
  EXPECT_EQ(vtp.values<double>(vtp.array("PointData", "force_N")), flat(s.forces_N));
  EXPECT_EQ(vtp.values<std::int64_t>(vtp.array("Polys", "connectivity")),
            (std::vector<std::int64_t>{0, 1, 2, 1, 3, 2}));
  EXPECT_EQ(vtp.values<std::int64_t>(vtp.array("Polys", "offsets")),
            (std::vector<std::int64_t>{3, 6}));
  expect_block_fully_used(vtp);

  const std::vector<double> pressure = {1, 2, 3, 4};
  millsim::io::write_vtp_surface(file("plain.vtp"), s.nodes_m, s.triangles,
                                 {{"pressure_Pa", pressure}});
  const Vtp plain = parse_vtp(file("plain.vtp"));
  EXPECT_EQ(plain.values<double>(plain.array("PointData", "pressure_Pa")), pressure);
}

TEST_F(VtkTest, BadArraysAreRejectedWithoutLeavingAFile) {
  const std::vector<Vec3> positions(3, Vec3::Zero());
  const std::vector<double> two = {1, 2};
  EXPECT_THROW(millsim::io::write_vtp_points(file("a.vtp"), positions, {{"radius_m", two}}),
               millsim::Error);
  const std::vector<millsim::geometry::Triangle> triangles = {{0, 1, 3}};
  EXPECT_THROW(millsim::io::write_vtp_surface(file("b.vtp"), positions, triangles), millsim::Error);
  EXPECT_TRUE(listing().empty());
  EXPECT_THROW(millsim::io::write_vtp_points(file("no_such_folder/c.vtp"), positions),
               millsim::Error);
}

// Parses series.pvd: the DataSet entries, checking the file is complete.
std::vector<Attributes> pvd_entries(const std::filesystem::path& path) {
  const std::string text = read_file(path);
  EXPECT_TRUE(text.starts_with("<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\""));
  EXPECT_TRUE(text.ends_with("  </Collection>\n</VTKFile>\n"));
  std::vector<Attributes> out;
  for (const Tag& t : tags_of(text)) {
    if (t.name == "DataSet") out.push_back(t.attributes);
  }
  return out;
}

TEST_F(VtkTest, PvdSeriesIsRewrittenCompleteAfterEveryFrame) {
  PvdSeries series(file("series.pvd"));
  const std::vector<PvdEntry> frames = {{0.0, "balls_000000.vtp", "balls"},
                                        {0.0, "shell_000000.vtp", "shell"},
                                        {0.1, "balls_000001.vtp", "balls"},
                                        {0.1, "shell_000001.vtp", "shell"},
                                        {1.0 / 3.0, "balls_000002.vtp", "balls"}};
  for (std::size_t n = 0; n < frames.size(); ++n) {
    series.add(frames[n].time_s, frames[n].file, frames[n].part);
    const auto entries = pvd_entries(file("series.pvd"));
    ASSERT_EQ(entries.size(), n + 1);
    for (std::size_t i = 0; i <= n; ++i) {
      EXPECT_EQ(std::stod(entries[i].at("timestep")), frames[i].time_s);  // round-trips exactly
      EXPECT_EQ(entries[i].at("file"), frames[i].file);
      EXPECT_EQ(entries[i].at("name"), frames[i].part);
      EXPECT_EQ(entries[i].at("part"), frames[i].part == "balls" ? "0" : "1");
    }
    EXPECT_EQ(listing(), std::vector<std::string>{"series.pvd"});
  }

  // An absolute path inside the folder is stored relative to it; a restarted series goes on.
  PvdSeries resumed(file("series.pvd"), series.entries());
  resumed.add(2.0, file("balls_000003.vtp"), "balls");
  const auto entries = pvd_entries(file("series.pvd"));
  ASSERT_EQ(entries.size(), frames.size() + 1);
  EXPECT_EQ(entries.back().at("file"), "balls_000003.vtp");
}

TEST_F(VtkTest, PvdNamesAreEscaped) {
  PvdSeries series(file("series.pvd"));
  series.add(0.5, "a&b.vtp", "x<y>\"z\"");
  const auto entries = pvd_entries(file("series.pvd"));
  ASSERT_EQ(entries.size(), 1u);
  EXPECT_EQ(entries[0].at("file"), "a&amp;b.vtp");
  EXPECT_EQ(entries[0].at("name"), "x&lt;y&gt;&quot;z&quot;");
  EXPECT_THROW(series.add(std::nan(""), "c.vtp", "balls"), millsim::Error);
}

}  // namespace
