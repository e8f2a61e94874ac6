// The liner over its life (`millsim wear-cycle`): the liner as one mesh, worn by an accelerated
// multiple of the depth one simulated cycle wore off it, with its lifter bars' profiles. The
// command (app/wear_cycle_command.cpp) runs the cycles; this is the geometry between them.
#pragma once

#include <span>
#include <string>
#include <vector>

#include "millsim/geometry/lifter_shape.hpp"
#include "millsim/geometry/surface.hpp"
#include "millsim/sim/scenario.hpp"

namespace millsim::study {

// The scenario's liner as one mesh named "liner": its STL liner, or its parametric shell and
// lifter bars together. End walls are not part of it (they wear, but are not moved).
geometry::TriangleMesh initial_liner(const sim::Scenario& scenario);

// Per triangle of `liner`, the depth a run's wear_map.csv reports for its "liner" surface.
// Throws millsim::Error naming the file when it holds another number of liner triangles.
std::vector<double> liner_depths(const std::string& wear_map_csv_path,
                                 const geometry::TriangleMesh& liner);

// The lifter bars of a liner, by angle from +x: their profiles in the frame of their centre lines
// (geometry/lifter_shape.hpp), heights above the shell of radius shell_radius_m.
std::vector<geometry::LifterShape> liner_lifters(const geometry::TriangleMesh& liner,
                                                 double shell_radius_m);

struct WearStep {
  double acceleration = 1.0;       // the cycle's depths are multiplied by this
  double shell_radius_m = 0.0;     // of the unworn shell: lifter heights are counted from it
  double lifter_height_m = 0.0;    // of the unworn bars
  double max_lifter_fraction = 0;  // of lifter_height_m one cycle may wear away (else refused)
  double min_lifter_height_m = 0;  // a bar this low is worn through and removed
};

struct WornLiner {
  geometry::TriangleMesh liner;
  std::vector<std::string> removed;  // one message per worn-through bar
  double max_depth_m = 0.0;          // largest node move of the step
};

// The liner receded by acceleration × the triangle depths (shell and bars apart: the shell as
// one surface, the bars each on its own, geometry/worn_surface.hpp). Throws millsim::InputError
// naming --acceleration when a bar would lose more than max_lifter_fraction of the unworn height.
WornLiner wear_liner(const geometry::TriangleMesh& liner, std::span<const double> triangle_depth_m,
                     const WearStep& step);

}  // namespace millsim::study
