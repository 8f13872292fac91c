// A check of the atoms a style is given, at the start of each run: a NaN or an infinity in a
// position, velocity or spin, or a radius or mass that is not positive (a data file's NaN or
// negative diameter passes LAMMPS's own reading) would otherwise surface steps later as a
// non-finite force far from its cause, or not at all. One pass over the local atoms.
#pragma once

#include "atom.h"
#include "error.h"
#include "lammps.h"
#include "update.h"

#include <climits>
#include <cmath>
#include <mpi.h>
#include <string>

namespace jkrflow {

inline void check_atoms(LAMMPS_NS::LAMMPS *lmp, const char *who, int groupbit)
{
  LAMMPS_NS::Atom *atom = lmp->atom;
  double **x = atom->x, **v = atom->v, **omega = atom->omega_flag ? atom->omega : nullptr;
  const double *radius = atom->radius_flag ? atom->radius : nullptr, *rmass = atom->rmass_flag ? atom->rmass : nullptr;
  long bad = -1;
  int what = 0;
  for (int i = 0; i < atom->nlocal; i++) {
    if (!(atom->mask[i] & groupbit)) continue;
    int w = 0;
    for (int c = 0; c < 3 && !w; c++) {
      if (!std::isfinite(x[i][c])) w = 1;
      else if (!std::isfinite(v[i][c])) w = 2;
      else if (omega && !std::isfinite(omega[i][c])) w = 3;
    }
    if (!w && radius && !(radius[i] > 0.0 && std::isfinite(radius[i]))) w = 4;
    if (!w && rmass && !(rmass[i] > 0.0 && std::isfinite(rmass[i]))) w = 5;
    if (w && (bad < 0 || long(atom->tag[i]) < bad)) {
      bad = long(atom->tag[i]);
      what = w;
    }
  }
  // The lowest atom ID with a fault, on every rank, and what it is.
  struct { long tag; int rank; } in = {bad < 0 ? LONG_MAX : bad, 0}, out;
  MPI_Comm_rank(lmp->world, &in.rank);
  MPI_Allreduce(&in, &out, 1, MPI_LONG_INT, MPI_MINLOC, lmp->world);
  if (out.tag == LONG_MAX) return;
  long first[2] = {out.tag, what};
  MPI_Bcast(first, 2, MPI_LONG, out.rank, lmp->world);
  static const char *name[] = {"", "position", "velocity", "spin (omega)", "radius", "mass"};
  static const char *want[] = {"", "finite", "finite", "finite", "finite and > 0 (a diameter in the data file or set)",
                               "finite and > 0 (a density in the data file or set)"};
  lmp->error->all(FLERR, "{}: atom {} has a {} that is not {} at step {}", who, first[0], name[first[1]],
                  want[first[1]], lmp->update->ntimestep);
}

}  // namespace jkrflow

#include "comm.h"
#include "group.h"

namespace jkrflow {

// An empty group is most often a typo in a group command: a style given one does nothing, which
// a run would not show. A warning, once per style (a group may fill later: inserted particles).
inline void warn_if_empty(LAMMPS_NS::LAMMPS *lmp, const char *who, int igroup, bool &warned)
{
  if (warned) return;
  const LAMMPS_NS::bigint n = lmp->group->count(igroup);
  if (n > 0) return;
  warned = true;
  if (lmp->comm->me == 0)
    lmp->error->warning(FLERR, "{}: group {} holds no atoms: this style does nothing until it does", who,
                        lmp->group->names[igroup]);
}

}  // namespace jkrflow
