#include <fmt/format.h>

#include <optional>

#include "millsim/core/constants.hpp"
#include "millsim/core/rotation.hpp"
#include "millsim/sim/observers/observers.hpp"

namespace millsim::sim {

void FrameRecord::open() {
  series_ = std::make_unique<io::PvdSeries>(p_.folder / "series.pvd", entries_);
  if (p_.folder.continues()) series_->write();  // forget frames written after the checkpoint
}

void FrameRecord::start() {
  if (p_.scenario.output.vtk_interval_s <= 0) return;
  write_frame(0.0);
  next_frame_s_ = p_.scenario.output.vtk_interval_s;
}

void FrameRecord::observe(double t_s, double /*angle_rad*/, bool /*outer_stepped*/) {
  const double interval = p_.scenario.output.vtk_interval_s;
  if (interval > 0 && t_s >= next_frame_s_ - 1e-12) {
    write_frame(t_s);
    next_frame_s_ += interval;
  }
}

void FrameRecord::finish(double t_s) {
  if (p_.scenario.output.vtk_interval_s > 0 && frame_ > 0) write_frame(t_s);
}

// One frame: the structure, the pulp with the mill's surfaces and their load, the balls, and
// without the pulp the rigid mill's surfaces turned to the angle.
void FrameRecord::write_frame(double t_s) {
  if (p_.structure) series_->add(t_s, write_structure(p_.drive.angle_at(t_s)), "structure");
  if (p_.pulp) {
    const auto [pulp_name, mill_name] = write_pulp();
    series_->add(t_s, pulp_name, "pulp");
    series_->add(t_s, mill_name, "mill");
  }
  // The wear over every rank, once per frame (collective).
  const std::optional<analysis::LinerWear> wear =
      p_.wear ? std::optional<analysis::LinerWear>(p_.wear->summed()) : std::nullopt;
  if (p_.balls) {
    series_->add(t_s, write_balls(), "balls");
    if (!p_.pulp) series_->add(t_s, write_rigid_mill(wear ? &*wear : nullptr), "mill");
  }
  // Worn surfaces the mill part does not show: the FE lining, and with the pulp all of them.
  if (wear && (p_.pulp || p_.wear->rigid_surfaces() < wear->meshes().size()))
    series_->add(t_s, write_wear(p_.drive.angle_at(t_s), *wear), "wear");
  ++frame_;
}

std::string FrameRecord::write_balls() const {
  const dem::DemSystem& dem = p_.balls->dem();
  // In global order (over ranks, or one rank in spatial order: gathered).
  const bool gather = !dem.balls_in_number_order();
  const dem::Balls gathered = gather ? dem.gather_balls() : dem::Balls{};
  const dem::Balls& b = gather ? gathered : dem.balls();
  std::vector<Vec3> contact_force(b.size());
  for (std::size_t i = 0; i < b.size(); ++i)
    contact_force[i] = b.force_N[i] - b.mass_kg[i] * Vec3(0.0, -kStandardGravity_m_s2, 0.0);
  const std::string name = fmt::format("vtk/balls_{:06}.vtp", frame_);
  io::write_vtp_points(p_.folder / name, b.position_m, {{"radius_m", b.radius_m}},
                       {{"velocity_m_s", b.velocity_m_s},
                        {"omega_rad_s", b.omega_rad_s},
                        {"contact_force_N", contact_force}});
  return name;
}

namespace {

// Surfaces gathered into one polydata, turned to the mill's angle, with their index and, with a
// wear law, the wear depth per node and per triangle.
struct SurfaceFrame {
  std::vector<Vec3> nodes;
  std::vector<geometry::Triangle> tris;
  std::vector<double> part, node_depth, triangle_depth;

  void add(const geometry::TriangleMesh& m, const Mat3& rot, std::size_t index,
           const analysis::LinerWear* wear) {
    const Index base = static_cast<Index>(nodes.size());
    for (const Vec3& p : m.nodes_m) {
      nodes.push_back(rot * p);
      part.push_back(static_cast<double>(index));
    }
    for (const auto& t3 : m.triangles) tris.push_back({t3[0] + base, t3[1] + base, t3[2] + base});
    if (!wear) return;
    const std::vector<double> nd = wear->node_depth_m(index), td = wear->triangle_depth_m(index);
    node_depth.insert(node_depth.end(), nd.begin(), nd.end());
    triangle_depth.insert(triangle_depth.end(), td.begin(), td.end());
  }
  void write(const std::filesystem::path& path, bool with_wear) const {
    if (with_wear)
      io::write_vtp_surface(path, nodes, tris, {{"surface_id", part}, {"wear_depth_m", node_depth}},
                            {}, {{"wear_depth_m", triangle_depth}});
    else
      io::write_vtp_surface(path, nodes, tris, {{"surface_id", part}});
  }
};

}  // namespace

// The mill surfaces, turned to the current angle, as one polydata.
std::string FrameRecord::write_rigid_mill(const analysis::LinerWear* wear) const {
  const dem::DemSystem& dem = p_.balls->dem();
  const Mat3 rot = rotation_z(dem.wall_angle_rad());
  SurfaceFrame frame;
  for (std::size_t w = 0; w < dem.walls_body_frame().size(); ++w)
    frame.add(dem.walls_body_frame()[w], rot, w, wear);
  const std::string name = fmt::format("vtk/mill_{:06}.vtp", frame_);
  frame.write(p_.folder / name, wear != nullptr);
  return name;
}

// The worn surfaces the mill part leaves out, turned to the drive's angle (the FE lining in its
// reference shape).
std::string FrameRecord::write_wear(double angle_rad, const analysis::LinerWear& wear) const {
  const std::size_t first = p_.pulp ? 0 : p_.wear->rigid_surfaces();
  SurfaceFrame frame;
  for (std::size_t w = first; w < wear.meshes().size(); ++w)
    frame.add(wear.meshes()[w], rotation_z(angle_rad), w, &wear);
  const std::string name = fmt::format("vtk/wear_{:06}.vtp", frame_);
  frame.write(p_.folder / name, true);
  return name;
}

void FrameRecord::save(io::ArchiveWriter& a) const {
  a.field("frame", frame_);
  a.field("next_frame_s", next_frame_s_);
  a.field("series", series_ ? series_->entries() : entries_);
}

void FrameRecord::load(io::ArchiveReader& a) {
  a.field("frame", frame_);
  a.field("next_frame_s", next_frame_s_);
  a.field("series", entries_);
}

}  // namespace millsim::sim
