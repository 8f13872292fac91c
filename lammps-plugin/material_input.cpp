#include "material_input.h"

#include "error.h"
#include "lammps.h"
#include "utils.h"

#include <cmath>
#include <cstring>

namespace jkrflow {

const char *const MaterialInput::keywords[N] = {"E", "nu", "e", "mu", "gamma", "hysteresis"};

bool MaterialInput::read(LAMMPS_NS::LAMMPS *lmp, const char *who, int narg, char **arg, int &iarg, bool allow_rigid)
{
  int k = 0;
  while (k < N && strcmp(arg[iarg], keywords[k]) != 0) k++;
  if (k == N) return false;
  if (iarg + 1 >= narg) lmp->error->all(FLERR, "{}: keyword {} has no value", who, arg[iarg]);
  if (k == E && allow_rigid && strcmp(arg[iarg + 1], "rigid") == 0) value[k] = HUGE_VAL;
  else value[k] = LAMMPS_NS::utils::numeric(FLERR, arg[iarg + 1], false, lmp);
  have[k] = true;
  iarg += 2;
  return true;
}

void MaterialInput::check(LAMMPS_NS::LAMMPS *lmp, const char *who, const char *owner, bool allow_rigid)
{
  static const char *const names[N] = {"Young's modulus", "Poisson ratio", "restitution coefficient",
                                       "sliding friction coefficient", "surface energy",
                                       "adhesion hysteresis (Delta gamma / gamma)"};
  if (have[GAMMA] && value[GAMMA] == 0.0 && !have[HYSTERESIS]) {
    value[HYSTERESIS] = 0.0;
    have[HYSTERESIS] = true;
  }
  auto *error = lmp->error;
  for (int k = 0; k < N; k++)
    if (!have[k]) error->all(FLERR, "{}: missing {}{} '{}'", who, k <= NU ? owner : "", names[k], keywords[k]);
  const double *m = value;
  if (!(m[E] > 0.0))
    error->all(FLERR, "{}: {}Young's modulus E = {} must be > 0{}", who, owner, m[E], allow_rigid ? " (or rigid)" : "");
  if (!(m[NU] > -1.0 && m[NU] <= 0.5)) error->all(FLERR, "{}: {}Poisson ratio nu = {} must be in (-1, 0.5]", who, owner, m[NU]);
  if (!(m[RESTITUTION] > 0.0 && m[RESTITUTION] <= 1.0))
    error->all(FLERR, "{}: restitution e = {} must be in (0, 1]", who, m[RESTITUTION]);
  if (!(m[MU] >= 0.0)) error->all(FLERR, "{}: friction mu = {} must be >= 0", who, m[MU]);
  if (!(m[GAMMA] >= 0.0)) error->all(FLERR, "{}: surface energy gamma = {} must be >= 0", who, m[GAMMA]);
  if (!(m[HYSTERESIS] >= 0.0)) error->all(FLERR, "{}: hysteresis = {} must be >= 0", who, m[HYSTERESIS]);
}

}  // namespace jkrflow
