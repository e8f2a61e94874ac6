// Structured hexahedral box meshes for the FEM tests (fem/box_mesh.hpp), under the tests' names.
#pragma once

#include "millsim/fem/box_mesh.hpp"

namespace millsim::test {

using Box = fem::BoxMesh;
using fem::box_mesh;
using fem::nodes_on_plane;

}  // namespace millsim::test
