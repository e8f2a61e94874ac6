#include "millsim/fem/element.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>

#include "millsim/fem/mesh.hpp"

namespace millsim::fem {

namespace {

// Gauss points of the 2-point rule on [-1, 1] (weights 1).
constexpr double kGauss2 = 0.57735026918962576;  // 1 / sqrt(3)

// Shape-function values of the trilinear hexahedron at xi.
std::array<double, 8> hex_shape(const Vec3& xi) {
  std::array<double, 8> n{};
  for (int a = 0; a < 8; ++a)
    n[a] = 0.125 * (1.0 + kHexNodeXi[a][0] * xi[0]) * (1.0 + kHexNodeXi[a][1] * xi[1]) *
           (1.0 + kHexNodeXi[a][2] * xi[2]);
  return n;
}

template <std::size_t N>
Mat3 deformation_gradient(const std::array<Vec3, N>& x, const std::array<Vec3, N>& grad) {
  Mat3 F = Mat3::Zero();
  for (std::size_t a = 0; a < N; ++a) F.noalias() += x[a] * grad[a].transpose();
  return F;
}

std::array<Vec3, 8> gauss_points() {
  std::array<Vec3, 8> p;
  for (int g = 0; g < 8; ++g)
    p[g] = Vec3(kHexNodeXi[g][0], kHexNodeXi[g][1], kHexNodeXi[g][2]) * kGauss2;
  return p;
}

// Damping stress (as a first Piola–Kirchhoff stress) and its dissipation rate per unit reference
// volume, from the velocity gradient. length_m is the element's current size for the bulk
// viscosity.
Mat3 damping_piola(const Material& mat, const ElementDamping& d, const Mat3& F, const Mat3& Fdot,
                   double length_m, double& power_per_volume) {
  power_per_volume = 0.0;
  if (d.stiffness_beta_s <= 0.0 && d.bulk_linear <= 0.0 && d.bulk_quadratic <= 0.0)
    return Mat3::Zero();
  const double J = F.determinant();
  const Mat3 Finv = F.inverse();
  const Mat3 L = Fdot * Finv;
  const Mat3 D = 0.5 * (L + L.transpose());
  const double eps_v = D.trace();
  Mat3 sigma = Mat3::Zero();
  if (d.stiffness_beta_s > 0.0)
    sigma += d.stiffness_beta_s *
             (mat.lame_lambda() * eps_v * Mat3::Identity() + 2.0 * mat.shear_modulus() * D);
  if (eps_v < 0.0) {
    const double rho = mat.density_kg_m3 / J;
    const double q = rho * length_m *
                     (d.bulk_quadratic * length_m * eps_v * eps_v -
                      d.bulk_linear * mat.wave_speed_m_s() * eps_v);
    sigma -= q * Mat3::Identity();
  }
  power_per_volume = J * (sigma.array() * D.array()).sum();  // per reference volume
  return J * sigma * Finv.transpose();
}

// Current size of a hexahedron for the bulk viscosity: the cube root of its volume.
double current_length(double volume0_m3, double det_F) {
  return std::cbrt(volume0_m3 * std::max(det_F, 0.0));
}

// Forces of an element with one (uniform) deformation gradient from the gradients grad: the
// stress, its damping part and f_a = V0 P grad_a. The one-point hexahedron adds its hourglass
// forces; the tetrahedron is exactly this.
template <std::size_t N>
ElementState uniform_strain_forces(const std::array<Vec3, N>& grad, double volume_m3,
                                   const Material& mat, const ElementDamping& damping,
                                   const std::array<Vec3, N>& x, const std::array<Vec3, N>& v,
                                   std::array<Vec3, N>& f) {
  ElementState s;
  s.F = deformation_gradient(x, grad);
  s.min_det_F = s.F.determinant();
  if (!(s.min_det_F > 0.0)) return s;
  s.P = first_piola_Pa(mat, s.F);
  s.strain_energy_J = strain_energy_density_J_m3(mat, s.F) * volume_m3;
  Mat3 P = s.P;
  if (damping.active()) {
    double damping_power = 0.0;
    P += damping_piola(mat, damping, s.F, deformation_gradient(v, grad),
                       current_length(volume_m3, s.min_det_F), damping_power);
    s.damping_power_W = damping_power * volume_m3;
  }
  const Mat3 PV = volume_m3 * P;
  for (std::size_t a = 0; a < N; ++a) f[a] = PV * grad[a];
  return s;
}

}  // namespace

std::array<Vec3, 8> hex_shape_gradients_natural(const Vec3& xi) {
  std::array<Vec3, 8> g;
  for (int a = 0; a < 8; ++a) {
    const double sx = kHexNodeXi[a][0], sy = kHexNodeXi[a][1], sz = kHexNodeXi[a][2];
    const double fx = 1.0 + sx * xi[0], fy = 1.0 + sy * xi[1], fz = 1.0 + sz * xi[2];
    g[a] = 0.125 * Vec3(sx * fy * fz, fx * sy * fz, fx * fy * sz);
  }
  return g;
}

HexFull hex_full_reference(const std::array<Vec3, 8>& X) {
  HexFull r;
  const std::array<Vec3, 8> gp = gauss_points();
  for (int g = 0; g < 8; ++g) {
    const std::array<Vec3, 8> dn = hex_shape_gradients_natural(gp[g]);
    Mat3 J = Mat3::Zero();  // J_ij = dX_i / dxi_j
    for (int a = 0; a < 8; ++a) J.noalias() += X[a] * dn[a].transpose();
    const double det = J.determinant();
    const Mat3 JinvT = J.inverse().transpose();
    for (int a = 0; a < 8; ++a) r.grad[g][a] = JinvT * dn[a];
    r.weight_m3[g] = det;
    r.volume_m3 += det;
  }
  return r;
}

HexReduced hex_reduced_reference(const std::array<Vec3, 8>& X) {
  // The mean gradient is the volume integral of dN/dX over the element, which 2 x 2 x 2 Gauss
  // integrates exactly for the trilinear map (the integrand is at most cubic in each coordinate).
  const HexFull full = hex_full_reference(X);
  HexReduced r;
  r.volume_m3 = full.volume_m3;
  for (int a = 0; a < 8; ++a) {
    Vec3 b = Vec3::Zero();
    for (int g = 0; g < 8; ++g) b += full.weight_m3[g] * full.grad[g][a];
    r.grad[a] = b / r.volume_m3;
    r.gradient_norm2 += b.squaredNorm();
  }
  // Hourglass base vectors: the bilinear and trilinear modes xi eta, eta zeta, zeta xi, xi eta
  // zeta at the nodes.
  for (int a = 0; a < 8; ++a) {
    const double sx = kHexNodeXi[a][0], sy = kHexNodeXi[a][1], sz = kHexNodeXi[a][2];
    const double base[4] = {sx * sy, sy * sz, sz * sx, sx * sy * sz};
    for (int m = 0; m < 4; ++m) r.gamma[m][a] = base[m];
  }
  for (int m = 0; m < 4; ++m) {
    Vec3 gx = Vec3::Zero();  // Gamma . X
    for (int b = 0; b < 8; ++b) gx += r.gamma[m][b] * X[b];
    std::array<double, 8> g{};
    for (int a = 0; a < 8; ++a) g[a] = 0.125 * (r.gamma[m][a] - gx.dot(r.grad[a]));
    r.gamma[m] = g;
  }
  // Physical stabilisation in natural components q_nat = J0^-1 q (J0 at the centre, columns the
  // half-edge vectors j_xi, j_eta, j_zeta; the element length along axis i is L_i = 2 |j_i|). The
  // energy 1/2 k (|j_i| q_nat_i)^2 with k = 4/3 E V / L_i^2 gives the diagonal entry V / 3 for a
  // bending component; the twist component gets V / 3 sum_k |j_i|^2 / |j_k|^2 over the mode's two
  // axes k. The trilinear mode xi eta zeta has no continuum counterpart and gets a third of the
  // twist stiffness about every axis.
  Mat3 J0 = Mat3::Zero();
  const std::array<Vec3, 8> dn0 = hex_shape_gradients_natural(Vec3::Zero());
  for (int a = 0; a < 8; ++a) J0.noalias() += X[a] * dn0[a].transpose();
  const Mat3 J0inv = J0.inverse();
  const Vec3 len2(J0.col(0).squaredNorm(), J0.col(1).squaredNorm(), J0.col(2).squaredNorm());
  const double third = r.volume_m3 / 3.0;
  constexpr int kModeAxes[3][3] = {{0, 1, 2}, {1, 2, 0}, {2, 0, 1}};  // alpha, beta, gamma
  for (int m = 0; m < 4; ++m) {
    Vec3 bend = Vec3::Zero(), twist = Vec3::Zero();
    if (m < 3) {
      const int al = kModeAxes[m][0], be = kModeAxes[m][1], ga = kModeAxes[m][2];
      bend[al] = third;
      bend[be] = third;
      twist[ga] = third * (len2[ga] / len2[al] + len2[ga] / len2[be]);
    } else {
      for (int i = 0; i < 3; ++i)
        for (int k = 0; k < 3; ++k)
          if (k != i) twist[i] += third / 3.0 * len2[i] / len2[k];
    }
    r.bending[m] = J0inv.transpose() * bend.asDiagonal() * J0inv;
    r.twist[m] = J0inv.transpose() * twist.asDiagonal() * J0inv;
  }
  return r;
}

Tet tet_reference(const std::array<Vec3, 4>& X) {
  Tet t;
  Mat3 J;
  J.col(0) = X[1] - X[0];
  J.col(1) = X[2] - X[0];
  J.col(2) = X[3] - X[0];
  t.volume_m3 = J.determinant() / 6.0;
  const Mat3 JinvT = J.inverse().transpose();
  // N1 = xi, N2 = eta, N3 = zeta, N0 = 1 - xi - eta - zeta.
  t.grad[1] = JinvT.col(0);
  t.grad[2] = JinvT.col(1);
  t.grad[3] = JinvT.col(2);
  t.grad[0] = -(t.grad[1] + t.grad[2] + t.grad[3]);
  return t;
}

std::array<double, 8> hex_lumped_mass_kg(const std::array<Vec3, 8>& X, double density_kg_m3) {
  std::array<double, 8> m{};
  const HexFull full = hex_full_reference(X);
  const std::array<Vec3, 8> gp = gauss_points();
  for (int g = 0; g < 8; ++g) {
    const std::array<double, 8> n = hex_shape(gp[g]);
    for (int a = 0; a < 8; ++a) m[a] += density_kg_m3 * n[a] * full.weight_m3[g];
  }
  return m;
}

double hex_characteristic_length_m(const std::array<Vec3, 8>& x) {
  double area_max = 0.0;
  for (const auto& f : kHexFaces) {
    // Area of a (possibly warped) quadrilateral: half the norm of the cross product of its
    // diagonals.
    const double area = 0.5 * (x[f[2]] - x[f[0]]).cross(x[f[3]] - x[f[1]]).norm();
    area_max = std::max(area_max, area);
  }
  const HexFull full = hex_full_reference(x);
  return area_max > 0.0 ? std::max(full.volume_m3, 0.0) / area_max : 0.0;
}

double tet_characteristic_length_m(const std::array<Vec3, 4>& x) {
  const double volume = (x[1] - x[0]).dot((x[2] - x[0]).cross(x[3] - x[0])) / 6.0;
  double area_max = 0.0;
  for (const auto& f : kTetFaces)
    area_max = std::max(area_max, 0.5 * (x[f[1]] - x[f[0]]).cross(x[f[2]] - x[f[0]]).norm());
  return area_max > 0.0 ? 3.0 * std::max(volume, 0.0) / area_max : 0.0;  // smallest height
}

ElementState hex_reduced_forces(const HexReduced& ref, const Material& mat,
                                const ElementDamping& damping, const HourglassControl& hourglass,
                                const std::array<Vec3, 8>& x, const std::array<Vec3, 8>& v,
                                std::array<Vec3, 8>& f) {
  ElementState s = uniform_strain_forces(ref.grad, ref.volume_m3, mat, damping, x, v, f);
  if (!(s.min_det_F > 0.0)) return s;

  // Hourglass forces f_a = sum_m gamma_ma H_m q_m from the modal displacements or velocities
  // q_m = sum_b gamma_mb x_b (or v_b).
  double power = 0.0;
  if (hourglass.form == HourglassForm::physical) {
    // Reference-frame stiffness K_m pulled to the current frame, H_m = F^-T K_m F^-1: it turns
    // with the element, so a rotated element keeps its hourglass resistance (objective).
    const Mat3 Finv = s.F.inverse();
    const double E = mat.shear_modulus() * (3.0 * mat.lame_lambda() + 2.0 * mat.shear_modulus()) /
                     (mat.lame_lambda() + mat.shear_modulus());
    for (int m = 0; m < 4; ++m) {
      Vec3 q = Vec3::Zero();
      for (int a = 0; a < 8; ++a) q += ref.gamma[m][a] * x[a];
      const Mat3 K =
          hourglass.coefficient * (E * ref.bending[m] + mat.shear_modulus() * ref.twist[m]);
      const Vec3 q_ref = Finv * q;
      const Vec3 Kq = K * q_ref;
      const Vec3 fq = Finv.transpose() * Kq;
      s.hourglass_energy_J += 0.5 * q_ref.dot(Kq);
      for (int a = 0; a < 8; ++a) f[a] += ref.gamma[m][a] * fq;
    }
    return s;
  }
  double scale = 0.0;
  if (hourglass.form == HourglassForm::stiffness) {
    // k = kappa 2 mu sum_a |b_a|^2 / V0: shear-based, since hourglass modes are bending-like and
    // isochoric, so near-incompressible rubber is not stiffened by its bulk modulus.
    scale = hourglass.coefficient * 2.0 * mat.shear_modulus() * ref.gradient_norm2 / ref.volume_m3;
  } else {
    scale = hourglass.coefficient * mat.density_kg_m3 * mat.wave_speed_m_s() *
            std::sqrt(ref.gradient_norm2);
  }
  const std::array<Vec3, 8>& field = hourglass.form == HourglassForm::stiffness ? x : v;
  for (int m = 0; m < 4; ++m) {
    Vec3 q = Vec3::Zero();
    for (int a = 0; a < 8; ++a) q += ref.gamma[m][a] * field[a];
    const Vec3 fq = scale * q;
    if (hourglass.form == HourglassForm::stiffness) {
      s.hourglass_energy_J += 0.5 * scale * q.squaredNorm();
    } else {
      power += fq.dot(q);  // sum_a f_a . v_a = c |q_dot|^2 >= 0
    }
    for (int a = 0; a < 8; ++a) f[a] += ref.gamma[m][a] * fq;
  }
  s.damping_power_W += power;
  return s;
}

ElementState hex_full_forces(const HexFull& ref, const Material& mat, const ElementDamping& damping,
                             const std::array<Vec3, 8>& x, const std::array<Vec3, 8>& v,
                             std::array<Vec3, 8>& f) {
  ElementState s;
  s.F = Mat3::Zero();
  s.min_det_F = std::numeric_limits<double>::infinity();
  for (auto& fa : f) fa.setZero();
  const double length = std::cbrt(ref.volume_m3);
  for (int g = 0; g < 8; ++g) {
    const Mat3 F = deformation_gradient(x, ref.grad[g]);
    const double det = F.determinant();
    s.min_det_F = std::min(s.min_det_F, det);
    if (!(det > 0.0)) return s;
    const Mat3 P0 = first_piola_Pa(mat, F);
    double damping_power = 0.0;
    const Mat3 P = P0 + damping_piola(mat, damping, F, deformation_gradient(v, ref.grad[g]),
                                      length * std::cbrt(det), damping_power);
    const double w = ref.weight_m3[g];
    s.F += w * F;
    s.P += w * P0;
    s.strain_energy_J += w * strain_energy_density_J_m3(mat, F);
    s.damping_power_W += w * damping_power;
    const Mat3 PW = w * P;
    for (int a = 0; a < 8; ++a) f[a] += PW * ref.grad[g][a];
  }
  s.F /= ref.volume_m3;
  s.P /= ref.volume_m3;
  return s;
}

ElementState tet_forces(const Tet& ref, const Material& mat, const ElementDamping& damping,
                        const std::array<Vec3, 4>& x, const std::array<Vec3, 4>& v,
                        std::array<Vec3, 4>& f) {
  return uniform_strain_forces(ref.grad, ref.volume_m3, mat, damping, x, v, f);
}

double element_max_frequency_rad_s(
    const std::vector<Vec3>& X, const std::vector<double>& mass_kg,
    const std::function<void(const std::vector<Vec3>&, std::vector<Vec3>&)>& forces) {
  const int n = static_cast<int>(X.size());
  const int dof = 3 * n;
  double size = 0.0;
  for (const Vec3& p : X) size = std::max(size, (p - X[0]).norm());
  const double h = 1e-6 * size;
  Eigen::MatrixXd K(dof, dof);
  std::vector<Vec3> x = X, fp(X.size()), fm(X.size());
  for (int j = 0; j < dof; ++j) {
    x[j / 3][j % 3] = X[j / 3][j % 3] + h;
    forces(x, fp);
    x[j / 3][j % 3] = X[j / 3][j % 3] - h;
    forces(x, fm);
    x[j / 3][j % 3] = X[j / 3][j % 3];
    for (int i = 0; i < dof; ++i) K(i, j) = (fp[i / 3][i % 3] - fm[i / 3][i % 3]) / (2.0 * h);
  }
  Eigen::MatrixXd A(dof, dof);
  for (int i = 0; i < dof; ++i)
    for (int j = 0; j < dof; ++j)
      A(i, j) = 0.5 * (K(i, j) + K(j, i)) / std::sqrt(mass_kg[i / 3] * mass_kg[j / 3]);
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(A, Eigen::EigenvaluesOnly);
  return std::sqrt(std::max(eig.eigenvalues().maxCoeff(), 0.0));
}

double element_stable_dt_s(double omega_max_rad_s, const ElementDamping& damping) {
  double omega = omega_max_rad_s;
  if (damping.bulk_linear > 0.0)
    omega *= damping.bulk_linear + std::sqrt(1.0 + damping.bulk_linear * damping.bulk_linear);
  if (damping.stiffness_beta_s <= 0.0) return 2.0 / omega;
  const double xi = 0.5 * damping.stiffness_beta_s * omega;
  return 2.0 / omega * (std::sqrt(1.0 + xi * xi) - xi);
}

}  // namespace millsim::fem
