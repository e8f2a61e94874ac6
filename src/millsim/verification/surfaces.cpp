// Walls at rest for the verification tanks and channels.
#include "millsim/verification/surfaces.hpp"

#include "millsim/geometry/box.hpp"

namespace millsim::verification {

geometry::Surface box_surface(const Vec3& lo, const Vec3& hi, const std::string& name) {
  return geometry::surface_at_rest(geometry::closed_box(lo, hi, name));
}

geometry::Surface plate_surface(const Vec3& origin, const Vec3& u, const Vec3& v,
                                const std::string& name) {
  return geometry::surface_at_rest(geometry::rectangle(origin, u, v, name));
}

}  // namespace millsim::verification
