// The layout of what the two sides exchange per particle, defined here once: the particle record
// (DEM -> CFD), the sample (CFD -> DEM) and the per-atom sample array that fix cfd/couple keeps and
// fix fluid/force reads (the sample without its found flag). Plain enums, C++11, no MPI.
#pragma once

namespace jkrflow {
namespace coupler {

/// What a particle record holds (DEM -> CFD), in doubles: the interval-averaged fluid force on the
/// particle and its drag coefficient k (F_drag = k (u_f - v), interval-averaged), which the
/// implicit momentum source takes per cell as K = sum(k)/(rho_f V).
enum ParticleField : int {
  p_id, p_x, p_y, p_z, p_vx, p_vy, p_vz, p_radius, p_fx, p_fy, p_fz, p_k, particle_width
};

/// What a sample holds (CFD -> DEM), in doubles: found (1: the position is in one of this rank's
/// cells), the fluid velocity, its vorticity curl u (what fix fluid/force takes as omega_f) and
/// the fluid volume fraction.
enum SampleField : int { s_found, s_ux, s_uy, s_uz, s_wx, s_wy, s_wz, s_alpha, sample_width };

/// The per-atom fluid sample of a LAMMPS fix (fix cfd/couple's array, the source of fix
/// fluid/force's `field fix ID`): the sample's fields without the found flag, in the same order.
enum SampleColumn : int {
  col_u = s_ux - 1,          // u_f, 3 columns
  col_omega = s_wx - 1,      // omega_f = curl u_f, 3 columns
  col_alpha = s_alpha - 1,   // alpha_f
  sample_columns = sample_width - 1
};

}  // namespace coupler
}  // namespace jkrflow
