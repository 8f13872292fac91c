/* ----------------------------------------------------------------------
   jkrflow: pair_style jkr/rolling

   This version computes the normal contact: the JKR elastic force with hysteresis (a contact
   forms at delta = 0 on approach and holds in tension until delta < -deltaC) and the
   viscoelastic normal damping F = -2 sqrt(5/6) beta sqrt(2 E a m*) v_n. Tangential friction and
   rolling resistance are not computed yet (the doc page says so). gamma = 0 takes the Hertz path
   with no JKR work.
------------------------------------------------------------------------- */

#include "pair_jkr_rolling.h"

#include "lammps_compat.h"
#include "models/damping.h"
#include "models/jkr_contact.h"

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "fix_neigh_history.h"
#include "force.h"
#include "memory.h"
#include "modify.h"
#include "neigh_list.h"
#include "neighbor.h"
#include "update.h"
#include "utils.h"

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

using namespace LAMMPS_NS;
namespace jkr = jkrflow::jkr;

static const char *const HISTORY_ID = "JKRFLOW_HISTORY";

PairJKRRolling::PairJKRRolling(LAMMPS *lmp) :
    Pair(lmp), youngs(nullptr), poisson(nullptr), restitution(nullptr), gamma(nullptr),
    Eeff(nullptr), beta(nullptr), maxrad(nullptr), any_adhesive(false), any_damped(false),
    fix_history(nullptr), size_history(1)
{
  single_enable = 0;
  no_virial_fdotr_compute = 1;
  finitecutflag = 1;
  // History per contact: [0] the critical overlap deltaC, cached when the contact forms.
  // Scalars keep their sign when a pair changes owner.
  nondefault_history_transfer = 0;
  // Placeholder that keeps the history fix's place in the fix list (replaced in init_style).
  modify->add_fix(std::string(HISTORY_ID) + "_DUMMY" + std::to_string(instance_me) + " all DUMMY");
}

PairJKRRolling::~PairJKRRolling()
{
  if (copymode) return;
  const std::string id = std::string(HISTORY_ID) + (fix_history ? "" : "_DUMMY") + std::to_string(instance_me);
  if (modify->find_fix(id) >= 0) modify->delete_fix(id);
  if (allocated) {
    memory->destroy(setflag);
    memory->destroy(cutsq);
    memory->destroy(youngs);
    memory->destroy(poisson);
    memory->destroy(restitution);
    memory->destroy(gamma);
    memory->destroy(Eeff);
    memory->destroy(beta);
    delete[] maxrad;
  }
}

void PairJKRRolling::allocate()
{
  allocated = 1;
  const int n = atom->ntypes + 1;
  memory->create(setflag, n, n, "pair:setflag");
  for (int i = 0; i < n; i++)
    for (int j = 0; j < n; j++) setflag[i][j] = 0;
  memory->create(cutsq, n, n, "pair:cutsq");
  memory->create(youngs, n, n, "pair:youngs");
  memory->create(poisson, n, n, "pair:poisson");
  memory->create(restitution, n, n, "pair:restitution");
  memory->create(gamma, n, n, "pair:gamma");
  memory->create(Eeff, n, n, "pair:Eeff");
  memory->create(beta, n, n, "pair:beta");
  maxrad = new double[n];
}

void PairJKRRolling::settings(int narg, char **arg)
{
  if (narg > 0) error->all(FLERR, "Unknown pair_style jkr/rolling keyword: {}", arg[0]);
}

/* pair_coeff I J E <Pa> nu <-> e <-> gamma <J/m^2> (keywords in any order, all required) */

void PairJKRRolling::coeff(int narg, char **arg)
{
  if (narg < 2) error->all(FLERR, "Incorrect args for pair_coeff jkr/rolling: expected I J E v nu v e v gamma v");
  if (!allocated) allocate();
  int ilo, ihi, jlo, jhi;
  utils::bounds(FLERR, arg[0], 1, atom->ntypes, ilo, ihi, error);
  utils::bounds(FLERR, arg[1], 1, atom->ntypes, jlo, jhi, error);

  double E = -1.0, nu = -2.0, e = -1.0, g = -1.0;
  bool haveE = false, havenu = false, havee = false, haveg = false;
  for (int iarg = 2; iarg < narg; iarg += 2) {
    if (iarg + 1 >= narg) error->all(FLERR, "pair_coeff jkr/rolling: keyword {} has no value", arg[iarg]);
    const double v = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
    if (strcmp(arg[iarg], "E") == 0) { E = v; haveE = true; }
    else if (strcmp(arg[iarg], "nu") == 0) { nu = v; havenu = true; }
    else if (strcmp(arg[iarg], "e") == 0) { e = v; havee = true; }
    else if (strcmp(arg[iarg], "gamma") == 0) { g = v; haveg = true; }
    else error->all(FLERR, "pair_coeff jkr/rolling: unknown keyword {} (expected E, nu, e, gamma)", arg[iarg]);
  }
  if (!haveE) error->all(FLERR, "pair_coeff jkr/rolling: missing Young's modulus 'E'");
  if (!havenu) error->all(FLERR, "pair_coeff jkr/rolling: missing Poisson ratio 'nu'");
  if (!havee) error->all(FLERR, "pair_coeff jkr/rolling: missing restitution coefficient 'e'");
  if (!haveg) error->all(FLERR, "pair_coeff jkr/rolling: missing surface energy 'gamma'");
  if (!(E > 0.0)) error->all(FLERR, "pair_coeff jkr/rolling: Young's modulus E = {} must be > 0", E);
  if (!(nu > -1.0 && nu <= 0.5)) error->all(FLERR, "pair_coeff jkr/rolling: Poisson ratio nu = {} must be in (-1, 0.5]", nu);
  if (!(e > 0.0 && e <= 1.0)) error->all(FLERR, "pair_coeff jkr/rolling: restitution e = {} must be in (0, 1]", e);
  if (!(g >= 0.0)) error->all(FLERR, "pair_coeff jkr/rolling: surface energy gamma = {} must be >= 0", g);

  int count = 0;
  for (int i = ilo; i <= ihi; i++)
    for (int j = MAX(jlo, i); j <= jhi; j++) {
      youngs[i][j] = E;
      poisson[i][j] = nu;
      restitution[i][j] = e;
      gamma[i][j] = g;
      setflag[i][j] = 1;
      count++;
    }
  if (count == 0) error->all(FLERR, "Incorrect args for pair_coeff jkr/rolling: no type pair selected");
}

void PairJKRRolling::init_style()
{
  if (!atom->radius_flag || !atom->rmass_flag)
    error->all(FLERR, "pair_style jkr/rolling requires atom attributes radius and rmass (atom_style sphere)");
  if (comm->ghost_velocity == 0)
    error->all(FLERR, "pair_style jkr/rolling requires ghost atoms to store velocity: use 'comm_modify vel yes'");

  jkrflow::request_history_list(neighbor, this, instance_me);
  any_adhesive = any_damped = false;   // set by init_one for every type pair

  if (fix_history == nullptr) {
    const std::string cmd = fmt::format("{}{} all NEIGH_HISTORY {}", HISTORY_ID, instance_me, size_history);
    fix_history = (FixNeighHistory *) modify->replace_fix(
        std::string(HISTORY_ID) + "_DUMMY" + std::to_string(instance_me), cmd, 1);
    fix_history->pair = this;
  }

  // Largest radius of each type present now: the neighbor cutoff must reach r_i + r_j + deltaC.
  std::vector<double> onerad(atom->ntypes + 1, 0.0);
  for (int i = 0; i < atom->nlocal; i++)
    onerad[atom->type[i]] = MAX(onerad[atom->type[i]], atom->radius[i]);
  MPI_Allreduce(&onerad[1], &maxrad[1], atom->ntypes, MPI_DOUBLE, MPI_MAX, world);
}

double PairJKRRolling::init_one(int i, int j)
{
  if (setflag[i][j] == 0) {
    if (setflag[i][i] == 0 || setflag[j][j] == 0)
      error->all(FLERR, "pair_style jkr/rolling: no pair_coeff for types {} {} and none for {} {} or {} {} to mix from",
                 i, j, i, i, j, j);
    // Unlike types: the contact of two different materials (effective-value formula);
    // gamma and e of the interface as geometric means.
    Eeff[i][j] = jkr::effective_modulus(youngs[i][i], poisson[i][i], youngs[j][j], poisson[j][j]);
    restitution[i][j] = std::sqrt(restitution[i][i] * restitution[j][j]);
    gamma[i][j] = std::sqrt(gamma[i][i] * gamma[j][j]);
  } else {
    // An explicit pair_coeff I J gives one material for both sides of the contact.
    Eeff[i][j] = jkr::effective_modulus(youngs[i][j], poisson[i][j], youngs[i][j], poisson[i][j]);
  }
  beta[i][j] = jkrflow::damping::beta(restitution[i][j]);

  Eeff[j][i] = Eeff[i][j];
  beta[j][i] = beta[i][j];
  restitution[j][i] = restitution[i][j];
  gamma[j][i] = gamma[i][j];

  any_adhesive |= gamma[i][j] > 0.0;
  any_damped |= beta[i][j] != 0.0;

  double cut = maxrad[i] + maxrad[j];
  if (gamma[i][j] > 0.0 && maxrad[i] > 0.0 && maxrad[j] > 0.0) {
    // deltaC grows with R (as R^(1/3)): the largest pair of this type pair bounds it.
    const double R = jkr::effective_radius(maxrad[i], maxrad[j]);
    cut += jkr::scales(R, Eeff[i][j], gamma[i][j]).deltaC;
  }
  return cut;
}

void PairJKRRolling::compute(int eflag, int vflag)
{
  ev_init(eflag, vflag);
  // The feature set is fixed per run at init: a scene without adhesion or damping pays for neither.
  if (any_adhesive) {
    if (any_damped) eval<true, true>(); else eval<true, false>();
  } else {
    if (any_damped) eval<false, true>(); else eval<false, false>();
  }
}

template <bool ADHESIVE, bool DAMPED> void PairJKRRolling::eval()
{
  double **x = atom->x, **v = atom->v, **f = atom->f;
  const double *radius = atom->radius, *rmass = atom->rmass;
  const int *type = atom->type;
  const int nlocal = atom->nlocal;
  const int newton_pair = force->newton_pair;
  const int inum = list->inum;
  const int *ilist = list->ilist, *numneigh = list->numneigh;
  int **firstneigh = list->firstneigh;
  int **firsttouch = fix_history->firstflag;
  double **firsthistory = fix_history->firstvalue;

  for (int ii = 0; ii < inum; ii++) {
    const int i = ilist[ii];
    const int itype = type[i];
    const double xi = x[i][0], yi = x[i][1], zi = x[i][2], radi = radius[i];
    const int *jlist = firstneigh[i];
    int *touch = firsttouch[i];
    double *history = firsthistory[i];

    for (int jj = 0; jj < numneigh[i]; jj++) {
      const int j = jlist[jj] & NEIGHMASK;
      const double delx = xi - x[j][0], dely = yi - x[j][1], delz = zi - x[j][2];
      const double rsq = delx * delx + dely * dely + delz * delz;
      const double radsum = radi + radius[j];
      if (!touch[jj] && rsq >= radsum * radsum) continue;   // apart and never touched

      const int jtype = type[j];
      const double E = Eeff[itype][jtype], g = gamma[itype][jtype];
      const double r = std::sqrt(rsq);
      const double delta = radsum - r;
      const double R = radi * radius[j] / radsum;
      double *h = &history[size_history * jj];

      double a, fn;
      if (ADHESIVE && g > 0.0) {
        if (!touch[jj]) {                    // forms on approach at delta = 0
          touch[jj] = 1;
          h[0] = jkr::scales(R, E, g).deltaC;
        } else if (delta < -h[0]) {          // necking: the contact breaks at -deltaC
          touch[jj] = 0;
          h[0] = 0.0;
          continue;
        }
        a = jkr::contact_radius(delta, R, E, g);
        fn = jkr::force(a, R, E, g);
      } else {
        if (delta <= 0.0) {
          touch[jj] = 0;
          continue;
        }
        touch[jj] = 1;
        a = jkr::hertz_contact_radius(delta, R);
        fn = 4.0 * E * a * a * a / (3.0 * R);
      }

      const double rinv = 1.0 / r;
      if (DAMPED) {
        const double vn = ((v[i][0] - v[j][0]) * delx + (v[i][1] - v[j][1]) * dely +
                           (v[i][2] - v[j][2]) * delz) * rinv;
        const double meff = rmass[i] * rmass[j] / (rmass[i] + rmass[j]);
        fn -= jkrflow::damping::coefficient(beta[itype][jtype], 2.0 * E * a, meff) * vn;
      }

      const double fx = fn * delx * rinv, fy = fn * dely * rinv, fz = fn * delz * rinv;
      f[i][0] += fx;
      f[i][1] += fy;
      f[i][2] += fz;
      if (newton_pair || j < nlocal) {
        f[j][0] -= fx;
        f[j][1] -= fy;
        f[j][2] -= fz;
      }
      if (evflag) ev_tally_xyz(i, j, nlocal, newton_pair, 0.0, 0.0, fx, fy, fz, delx, dely, delz);
    }
  }
}

void PairJKRRolling::write_restart(FILE *fp)
{
  write_restart_settings(fp);
  for (int i = 1; i <= atom->ntypes; i++)
    for (int j = i; j <= atom->ntypes; j++) {
      fwrite(&setflag[i][j], sizeof(int), 1, fp);
      if (setflag[i][j]) {
        const double m[4] = {youngs[i][j], poisson[i][j], restitution[i][j], gamma[i][j]};
        fwrite(m, sizeof(double), 4, fp);
      }
    }
}

void PairJKRRolling::read_restart(FILE *fp)
{
  read_restart_settings(fp);
  allocate();
  const int me = comm->me;
  for (int i = 1; i <= atom->ntypes; i++)
    for (int j = i; j <= atom->ntypes; j++) {
      if (me == 0) utils::sfread(FLERR, &setflag[i][j], sizeof(int), 1, fp, nullptr, error);
      MPI_Bcast(&setflag[i][j], 1, MPI_INT, 0, world);
      if (setflag[i][j]) {
        double m[4];
        if (me == 0) utils::sfread(FLERR, m, sizeof(double), 4, fp, nullptr, error);
        MPI_Bcast(m, 4, MPI_DOUBLE, 0, world);
        youngs[i][j] = m[0];
        poisson[i][j] = m[1];
        restitution[i][j] = m[2];
        gamma[i][j] = m[3];
      }
    }
}

void PairJKRRolling::write_restart_settings(FILE *) {}
void PairJKRRolling::read_restart_settings(FILE *) {}
