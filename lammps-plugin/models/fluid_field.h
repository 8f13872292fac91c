// Prescribed (analytic) fluid fields for fix fluid/force: velocity and vorticity at a point, for
// scenes that need a known flow and no CFD. Pure functions. Pipe fields are along x with the axis
// through (y, z) = (c1, c2).
#pragma once

#include <cmath>

namespace jkrflow {
namespace field {

enum class Kind { uniform, shear, poiseuille, turbulent_pipe };

struct Field {
  Kind kind = Kind::uniform;
  double U[3] = {0.0, 0.0, 0.0};   // uniform: the velocity
  double G = 0.0, y0 = 0.0;        // shear: u_x = G (y - y0)
  double Ub = 0.0, R = 0.0;        // pipe: bulk velocity, radius
  double c1 = 0.0, c2 = 0.0;       // pipe axis position (y, z)
  double utau = 0.0, nu = 0.0;     // turbulent pipe: friction velocity, kinematic viscosity
};

constexpr double kappa = 0.41;
// Reichardt's constant, set so that the profile tends to ln(y+)/0.41 + 5.2 (Reichardt 1951):
// C + ln(kappa)/kappa = 5.2 (Reichardt's own 7.8 with kappa = 0.4 gives B = 5.5).
constexpr double reichardt_C = 5.2 + 2.1746931285567;   // -ln(0.41)/0.41

/// Reichardt's mean profile U+(y+) = ln(1 + kappa y+)/kappa + C (1 - e^(-y+/11) - (y+/11) e^(-y+/3)):
/// U+ = y+ at the wall and ln(y+)/0.41 + 5.2 in the log layer, smooth in between.
inline double reichardt(double yp)
{
  return std::log(1.0 + kappa * yp) / kappa +
         reichardt_C * (1.0 - std::exp(-yp / 11.0) - yp / 11.0 * std::exp(-yp / 3.0));
}

/// dU+/dy+ of Reichardt's profile.
inline double reichardt_slope(double yp)
{
  return 1.0 / (1.0 + kappa * yp) +
         reichardt_C * (std::exp(-yp / 11.0) / 11.0 - std::exp(-yp / 3.0) / 11.0 + yp / 33.0 * std::exp(-yp / 3.0));
}

/// Friction velocity of fully developed pipe flow at Re = Ub D/nu from Blasius, f = 0.316 Re^(-1/4):
/// u_tau = Ub sqrt(f/8) (Blasius: f = 0.316 Re^-1/4).
inline double blasius_friction_velocity(double Ub, double D, double nu)
{
  const double Re = Ub * D / nu;
  return Ub * std::sqrt(0.316 * std::pow(Re, -0.25) / 8.0);
}

/// Velocity u and vorticity omega = curl u at x.
inline void sample(const Field &f, const double *x, double *u, double *omega)
{
  u[0] = u[1] = u[2] = omega[0] = omega[1] = omega[2] = 0.0;
  switch (f.kind) {
    case Kind::uniform:
      u[0] = f.U[0];
      u[1] = f.U[1];
      u[2] = f.U[2];
      return;
    case Kind::shear:
      u[0] = f.G * (x[1] - f.y0);
      omega[2] = -f.G;   // omega_z = du_y/dx - du_x/dy
      return;
    case Kind::poiseuille:
    case Kind::turbulent_pipe: {
      const double dy = x[1] - f.c1, dz = x[2] - f.c2;
      const double r = std::sqrt(dy * dy + dz * dz);
      if (r >= f.R) return;   // outside the pipe: still fluid
      double dudr;           // u_x(r) and its radial derivative
      if (f.kind == Kind::poiseuille) {
        u[0] = 2.0 * f.Ub * (1.0 - r * r / (f.R * f.R));
        dudr = -4.0 * f.Ub * r / (f.R * f.R);
      } else {
        const double yp = (f.R - r) * f.utau / f.nu;
        u[0] = f.utau * reichardt(yp);
        dudr = -f.utau * f.utau / f.nu * reichardt_slope(yp);
      }
      if (r > 0.0) {
        // omega = curl(u_x(r) e_x) = (0, du/dz, -du/dy), du/dy = dudr dy/r, du/dz = dudr dz/r
        omega[1] = dudr * dz / r;
        omega[2] = -dudr * dy / r;
      }
      return;
    }
  }
}

}  // namespace field
}  // namespace jkrflow
