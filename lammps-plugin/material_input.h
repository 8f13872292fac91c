// The material keywords shared by pair_coeff jkr/rolling and fix wall/jkr (E nu e mu gamma
// hysteresis): reading them and checking them, with errors naming the parameter.
#pragma once

namespace LAMMPS_NS {
class LAMMPS;
}

namespace jkrflow {

struct MaterialInput {
  enum { E, NU, RESTITUTION, MU, GAMMA, HYSTERESIS, N };
  static const char *const keywords[N];
  double value[N] = {};
  bool have[N] = {};

  /// If arg[iarg] is one of the keywords, read its value (E may be "rigid", i.e. infinite, when
  /// allow_rigid), move iarg past it and return true; otherwise return false.
  bool read(LAMMPS_NS::LAMMPS *lmp, const char *who, int narg, char **arg, int &iarg, bool allow_rigid);

  /// Every keyword given (hysteresis may be left out when gamma = 0: no rolling resistance) and in
  /// range; else an error "who: [owner]Young's modulus E = -1 must be > 0" and the like.
  void check(LAMMPS_NS::LAMMPS *lmp, const char *who, const char *owner, bool allow_rigid);
};

}  // namespace jkrflow
