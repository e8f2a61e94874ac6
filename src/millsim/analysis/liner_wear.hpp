// The wear of the mill's surfaces: the worn volume of each contact (dem::WallWear) summed onto
// the triangles it lies on, and what a liner engineer reads from it: per surface and per lifter
// the worn volume, mass, mean and largest depth and their rates, the depth per triangle and per
// node for the VTK frames, and the rate extrapolated to 1 000 h of operation.
#pragma once

#include <span>
#include <string>
#include <vector>

#include "millsim/core/types.hpp"
#include "millsim/dem/state.hpp"
#include "millsim/geometry/surface.hpp"
#include "millsim/spatial/triangle_grid.hpp"

namespace millsim::analysis {

// Seconds in 1 000 hours of operation: the span a liner wear rate is quoted over.
inline constexpr double kThousandHours_s = 1000.0 * 3600.0;

// One region of the wear report: a whole surface, or one lifter bar of it.
struct WearRegion {
  std::string surface;
  int lifter = -1;  // 0-based lifter bar, -1: the whole surface
  std::size_t triangles = 0;
  double area_m2 = 0.0, volume_m3 = 0.0, mass_kg = 0.0;
  double mean_depth_m = 0.0;  // volume / area
  double max_depth_m = 0.0;   // of its triangles
  double volume_rate_m3_s = 0.0;
  double max_depth_rate_mm_per_1000h = 0.0;  // the deepest triangle's rate over 1 000 h
};

class LinerWear {
 public:
  // meshes: the worn surfaces in the frame the contacts' points are in (the mill's body frame);
  // lifter_surfaces: names of those whose connected parts off the shell radius are lifter bars
  // ("lifters", "liner"); density_kg_m3: of the liner, for the worn mass.
  LinerWear(std::vector<geometry::TriangleMesh> meshes,
            const std::vector<std::string>& lifter_surfaces, double density_kg_m3);

  // Adds the contacts' volumes of one step; `surface_offset` maps a contact's surface index onto
  // this map's (the FE lining's contacts come as surface 0). A contact on an exact surface
  // (triangle -1) is booked on the surface's triangle nearest its point.
  void add(std::span<const dem::WallWear> contacts, Index surface_offset = 0);
  void add_time(double dt_s) { window_s_ += dt_s; }

  const std::vector<geometry::TriangleMesh>& meshes() const { return meshes_; }
  const std::vector<double>& triangle_volume_m3(std::size_t s) const { return volume_[s]; }
  std::vector<double> triangle_depth_m(std::size_t s) const;
  // Area-weighted mean of the depths of the triangles round each node.
  std::vector<double> node_depth_m(std::size_t s) const;
  const std::vector<int>& triangle_lifter(std::size_t s) const { return lifter_[s]; }
  double triangle_area_m2(std::size_t s, std::size_t t) const { return area_[s][t]; }
  double window_s() const { return window_s_; }

  // Every surface, then every lifter bar of each, with totals over the window.
  std::vector<WearRegion> regions() const;
  double total_volume_m3() const;

  // Checkpoint state: the volumes per triangle and the time they were summed over.
  struct State {
    std::vector<std::vector<double>> volume_m3;
    double window_s = 0.0;
  };
  State state() const { return {volume_, window_s_}; }
  void restore(State s);  // throws millsim::Error when it does not fit the meshes

 private:
  Index nearest_triangle(std::size_t s, const Vec3& p) const;
  std::vector<geometry::TriangleMesh> meshes_;
  std::vector<std::vector<double>> volume_, area_;
  std::vector<std::vector<int>> lifter_;  // per triangle, -1 off the lifters
  std::vector<int> lifter_count_;
  std::vector<spatial::TriangleGrid> grids_;  // for the points of exact-surface contacts
  double density_kg_m3_ = 0.0;
  double window_s_ = 0.0;
};

// Lifter bar of each triangle of a liner mesh, -1 on the shell, the bars numbered by the angle
// of their centre from +x about +z. A liner of separate parts (triangles sharing nodes): the part
// of the largest area is the shell, the others are bars. One welded part: the shell is the
// triangles facing the axis within 5° at the shell's radius within 1 %, the bars the connected
// parts of the rest. With whole_mesh_is_lifters every part is a bar.
std::vector<int> lifter_of_triangles(const geometry::TriangleMesh& mesh,
                                     bool whole_mesh_is_lifters);

// wear.csv: one row per region (surface,lifter,triangles,area_m2,volume_m3,mass_kg,
// mean_depth_m,max_depth_m,volume_rate_m3_s,max_depth_rate_mm_per_1000h; lifter -1: the whole
// surface).
std::string wear_regions_csv(const LinerWear& wear);
// wear_map.csv: one row per triangle (surface,lifter,triangle,x_m,y_m,z_m,nx,ny,nz,area_m2,
// volume_m3,depth_m): its centroid and unit normal into the mill in the body frame, its wear.
std::string wear_map_csv(const LinerWear& wear);

}  // namespace millsim::analysis
