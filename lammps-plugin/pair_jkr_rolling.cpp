/* ----------------------------------------------------------------------
   jkrflow: pair_style jkr/rolling

   Sphere-sphere contacts of the paper's model. The loop here gathers the geometry of each pair
   and hands it to jkrflow::contact::evaluate (models/contact.h), the one implementation of the
   law that fix wall/jkr and the unit tests use too, with the normal law of the normal keyword
   (models/normal_laws.h), chosen once per run. Contact history (NEIGH_HISTORY, 11 values per
   contact, layout in models/normal_law.h): the normal law's slots (JKR: its scales cached at
   formation and the warm start of the contact-radius solve), the tangential and the rolling
   displacement.
------------------------------------------------------------------------- */

#include "pair_jkr_rolling.h"

#include "atom_checks.h"
#include "errors.h"
#include "models/normal_laws.h"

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

using namespace LAMMPS_NS;
namespace contact = jkrflow::contact;
namespace jkr = jkrflow::jkr;
using NormalLaws = jkrflow::contact::normal::Laws;

static const char *law_name(int law)
{
  const char *name = "?";
  NormalLaws::visit(law, [&](auto normal) { name = decltype(normal)::name; });
  return name;
}

static const char *const HISTORY_ID = "JKRFLOW_HISTORY";

PairJKRRolling::PairJKRRolling(LAMMPS *lmp) :
    Pair(lmp), material(nullptr), ntypes1(0), maxrad(nullptr), minrad(nullptr), minmass(nullptr),
    any_adhesive(false), any_damped(false), normal_(NormalLaws::find("jkr")), reduction(1.0),
    damping_size_(jkrflow::damping::Size::hertz), impact_velocity(0.0), min_steps(50.0),
    warned_dt(0.0), check_overlap(false), reported(false), fix_history(nullptr)
{
  single_enable = 1;
  single_extra = 7;
  svector = new double[single_extra];
  no_virial_fdotr_compute = 1;
  finitecutflag = 1;
  beyond_contact = 1;   // contacts are held in tension beyond r_i + r_j
  // The tangential displacement changes sign when a pair changes owner (transfer_history).
  nondefault_history_transfer = 1;
  // Placeholder that keeps the history fix's place in the fix list (replaced in init_style).
  modify->add_fix(std::string(HISTORY_ID) + "_DUMMY" + std::to_string(instance_me) + " all DUMMY");
}

PairJKRRolling::~PairJKRRolling()
{
  if (copymode) return;
  delete[] svector;
  const std::string id = std::string(HISTORY_ID) + (fix_history ? "" : "_DUMMY") + std::to_string(instance_me);
  if (modify->find_fix(id) >= 0) modify->delete_fix(id);
  if (allocated) {
    memory->destroy(setflag);
    memory->destroy(cutsq);
    memory->destroy(material);
    delete[] maxrad;
    delete[] minrad;
    delete[] minmass;
  }
}

void PairJKRRolling::allocate()
{
  allocated = 1;
  ntypes1 = atom->ntypes + 1;
  const int n = ntypes1;
  memory->create(setflag, n, n, "pair:setflag");
  for (int i = 0; i < n; i++)
    for (int j = 0; j < n; j++) setflag[i][j] = 0;
  memory->create(cutsq, n, n, "pair:cutsq");
  memory->create(material, n, n, (int) Mat::N, "pair:material");
  materials_.assign(n * n, contact::Material());
  maxrad = new double[n];
  minrad = new double[n];
  minmass = new double[n];
}

/* pair_style jkr/rolling [normal jkr|hertz|dmt] [stiffness_reduction f] [damping hertz|contact]
                         [impact_velocity v] [min_steps n] */

void PairJKRRolling::settings(int narg, char **arg)
{
  for (int iarg = 0; iarg < narg; iarg += 2) {
    if (iarg + 1 >= narg) error->all(FLERR, "pair_style jkr/rolling: keyword {} has no value", arg[iarg]);
    if (strcmp(arg[iarg], "normal") == 0) {
      normal_ = NormalLaws::find(arg[iarg + 1]);
      if (normal_ < 0)
        error->all(FLERR, "pair_style jkr/rolling: normal {} is not one of {}", arg[iarg + 1], NormalLaws::names());
      // The contact histories hold the slots of the law that wrote them.
      if (history_law_ >= 0 && normal_ != history_law_)
        error->all(FLERR, "pair_style jkr/rolling: the normal law cannot change from {} to {} within one simulation "
                   "(the contacts' histories are {}'s); start a new one (write_data and read_data keep the atoms, "
                   "and the contacts form anew)", law_name(history_law_), arg[iarg + 1], law_name(history_law_));
      continue;
    }
    if (strcmp(arg[iarg], "damping") == 0) {
      if (strcmp(arg[iarg + 1], "hertz") == 0) damping_size_ = jkrflow::damping::Size::hertz;
      else if (strcmp(arg[iarg + 1], "contact") == 0) damping_size_ = jkrflow::damping::Size::contact;
      else
        error->all(FLERR, "pair_style jkr/rolling: damping {} is not one of hertz (the paper's S_n = 2E sqrt(R delta)) "
                   "or contact (S_n = 2Ea)", arg[iarg + 1]);
      continue;
    }
    const double v = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
    if (strcmp(arg[iarg], "stiffness_reduction") == 0) {
      if (!(v > 0.0 && v <= 1.0))
        error->all(FLERR, "pair_style jkr/rolling: stiffness_reduction = {} must be in (0, 1]", v);
      reduction = v;
    } else if (strcmp(arg[iarg], "impact_velocity") == 0) {
      if (!(v > 0.0)) error->all(FLERR, "pair_style jkr/rolling: impact_velocity = {} must be > 0", v);
      impact_velocity = v;
    } else if (strcmp(arg[iarg], "min_steps") == 0) {
      if (!(v >= 1.0)) error->all(FLERR, "pair_style jkr/rolling: min_steps = {} must be >= 1", v);
      min_steps = v;
    } else {
      error->all(FLERR, "pair_style jkr/rolling: unknown keyword {} (expected normal, stiffness_reduction, "
                 "damping, impact_velocity, min_steps)", arg[iarg]);
    }
  }
}

/* pair_coeff I J E <Pa> nu <-> e <-> mu <-> gamma <J/m^2> hysteresis <->
   keywords in any order; hysteresis may be left out when gamma = 0 */

void PairJKRRolling::coeff(int narg, char **arg)
{
  if (narg < 2)
    error->all(FLERR, "Incorrect args for pair_coeff jkr/rolling: expected I J E v nu v e v mu v gamma v hysteresis v");
  if (!allocated) allocate();
  int ilo, ihi, jlo, jhi;
  utils::bounds(FLERR, arg[0], 1, atom->ntypes, ilo, ihi, error);
  utils::bounds(FLERR, arg[1], 1, atom->ntypes, jlo, jhi, error);

  jkrflow::MaterialInput in;
  for (int iarg = 2; iarg < narg;)
    if (!in.read(lmp, "pair_coeff jkr/rolling", narg, arg, iarg, false))
      error->all(FLERR, "pair_coeff jkr/rolling: unknown keyword {} (expected E, nu, e, mu, gamma, hysteresis)", arg[iarg]);
  in.check(lmp, "pair_coeff jkr/rolling", "", false);

  int count = 0;
  for (int i = ilo; i <= ihi; i++)
    for (int j = MAX(jlo, i); j <= jhi; j++) {
      for (int k = 0; k < Mat::N; k++) material[i][j][k] = in.value[k];
      setflag[i][j] = 1;
      count++;
    }
  if (count == 0) error->all(FLERR, "Incorrect args for pair_coeff jkr/rolling: no type pair selected");
}

void PairJKRRolling::init_style()
{
  // Before the neighbor lists, which an infinite radius or position would break
  jkrflow::check_atoms(lmp, "pair jkr/rolling", 1);   // every atom (group all)
  if (!atom->radius_flag || !atom->rmass_flag || !atom->omega_flag || !atom->torque_flag)
    error->all(FLERR, "pair_style jkr/rolling requires atom attributes radius, rmass, omega and torque (atom_style sphere)");
  if (comm->ghost_velocity == 0)
    error->all(FLERR, "pair_style jkr/rolling requires ghost atoms to store velocity: use 'comm_modify vel yes'");
  if (!atom->tag_enable) error->all(FLERR, "pair_style jkr/rolling requires atom IDs (contact history)");

  jkrflow::request_history_list(neighbor, this, instance_me);
  history_law_ = normal_;
  any_adhesive = any_damped = false;   // set by init_one for every type pair

  if (fix_history == nullptr) {
    const std::string cmd = fmt::format("{}{} all NEIGH_HISTORY {}", HISTORY_ID, instance_me,
                                        (int) contact::HISTORY_SIZE);
    fix_history = (FixNeighHistory *) modify->replace_fix(
        std::string(HISTORY_ID) + "_DUMMY" + std::to_string(instance_me), cmd, 1);
    fix_history->pair = this;
  }

  // Radii and masses of each type present now: the neighbor cutoff must reach r_i + r_j + deltaC
  // for the largest, and the shortest collision (the time-step check) is that of the smallest.
  const int n = atom->ntypes;
  std::vector<double> lmax(n + 1, 0.0), lmin(n + 1, HUGE_VAL), lmass(n + 1, HUGE_VAL);
  for (int i = 0; i < atom->nlocal; i++) {
    const int t = atom->type[i];
    lmax[t] = MAX(lmax[t], atom->radius[i]);
    lmin[t] = MIN(lmin[t], atom->radius[i]);
    lmass[t] = MIN(lmass[t], atom->rmass[i]);
  }
  MPI_Allreduce(&lmax[1], &maxrad[1], n, MPI_DOUBLE, MPI_MAX, world);
  MPI_Allreduce(&lmin[1], &minrad[1], n, MPI_DOUBLE, MPI_MIN, world);
  MPI_Allreduce(&lmass[1], &minmass[1], n, MPI_DOUBLE, MPI_MIN, world);
  check_overlap = true;
}

double PairJKRRolling::init_one(int i, int j)
{
  contact::Material &law = materials_[i * ntypes1 + j];
  const double f = reduction;
  double m[Mat::N];   // the interface values of e, mu, gamma, hysteresis
  const double *mi, *mj;
  if (setflag[i][j] == 0) {
    if (setflag[i][i] == 0 || setflag[j][j] == 0)
      error->all(FLERR, "pair_style jkr/rolling: no pair_coeff for types {} {} and none for {} {} or {} {} to mix from",
                 i, j, i, i, j, j);
    // Unlike types: the contact of two different materials (effective-value formulas);
    // the interface values e, mu, gamma, hysteresis as geometric means.
    mi = material[i][i];
    mj = material[j][j];
    for (int k = Mat::RESTITUTION; k < Mat::N; k++) m[k] = std::sqrt(mi[k] * mj[k]);
  } else {
    // An explicit pair_coeff I J gives one material for both sides of the contact.
    mi = mj = material[i][j];
    for (int k = Mat::RESTITUTION; k < Mat::N; k++) m[k] = mi[k];
  }
  law = contact::make_material(mi[Mat::E], mi[Mat::NU], mj[Mat::E], mj[Mat::NU], m[Mat::RESTITUTION], m[Mat::MU],
                          m[Mat::GAMMA], m[Mat::HYSTERESIS], f, damping_size_);
  materials_[j * ntypes1 + i] = law;

  if (f != 1.0 && comm->me == 0 && !reported)
    utils::logmesg(lmp, "pair jkr/rolling: stiffness reduction {:g}: types {} {}: effective modulus "
                   "{:.6g} -> {:.6g}, surface energy {:.6g} -> {:.6g} (gamma (E_mod/E)^(2/5), same sticking velocity)\n",
                   f, i, j, law.E / f, law.E, m[Mat::GAMMA], law.gamma);
  if (i == ntypes1 - 1 && j == ntypes1 - 1) reported = true;

  any_adhesive |= law.gamma > 0.0;
  NormalLaws::visit(normal_, [&](auto normal) {
    if (!decltype(normal)::adhesive && law.gamma > 0.0 && comm->me == 0 && !warned_unused_gamma) {
      error->warning(FLERR, "pair jkr/rolling: normal {} has no adhesion: gamma = {:g} of types {} {} is not used",
                     decltype(normal)::name, m[Mat::GAMMA], i, j);
      warned_unused_gamma = true;
    }
    if (!decltype(normal)::rolling_resistance && law.gamma > 0.0 && m[Mat::HYSTERESIS] > 0.0 && comm->me == 0 &&
        !warned_unused_hysteresis) {
      error->warning(FLERR, "pair jkr/rolling: normal {} has no rolling resistance: hysteresis = {:g} of types {} {} "
                     "is not used", decltype(normal)::name, m[Mat::HYSTERESIS], i, j);
      warned_unused_hysteresis = true;
    }
  });
  any_damped |= law.beta != 0.0;

  double cut = maxrad[i] + maxrad[j];
  if (maxrad[i] > 0.0 && maxrad[j] > 0.0) {
    // The law's hold beyond contact (JKR: deltaC, which grows with R as R^(1/3)): the largest pair
    // of this type pair bounds it.
    const double R = jkr::effective_radius(maxrad[i], maxrad[j]);
    NormalLaws::visit(normal_, [&](auto normal) { cut += decltype(normal)::extra_cutoff(law, R); });
  }
  return cut;
}

/* At the start of every run: warn when the time step resolves the shortest collision of the scene
   with fewer than min_steps steps. The collision time is the Hertz one at the impact velocity
   (the keyword, or twice the fastest particle's speed, or the sticking velocity if larger) and,
   for adhesive pairs, half the period of a stuck pair's oscillation about the equilibrium overlap. */

void PairJKRRolling::setup()
{
  double vmax = 0.0;
  if (impact_velocity <= 0.0) {
    double lv = 0.0;
    double **v = atom->v;
    for (int i = 0; i < atom->nlocal; i++) lv = MAX(lv, v[i][0] * v[i][0] + v[i][1] * v[i][1] + v[i][2] * v[i][2]);
    MPI_Allreduce(&lv, &vmax, 1, MPI_DOUBLE, MPI_MAX, world);
    vmax = 2.0 * std::sqrt(vmax);
  }
  double tmin = HUGE_VAL, vused = 0.0;
  int ti = 0, tj = 0;
  for (int i = 1; i < ntypes1; i++)
    for (int j = i; j < ntypes1; j++) {
      if (!(minrad[i] < HUGE_VAL && minrad[j] < HUGE_VAL)) continue;   // a type with no atoms
      const contact::Material &law = materials_[i * ntypes1 + j];
      const double R = jkr::effective_radius(minrad[i], minrad[j]);
      const double meff = minmass[i] * minmass[j] / (minmass[i] + minmass[j]);
      double vimp = impact_velocity > 0.0 ? impact_velocity : vmax, tstuck = HUGE_VAL;
      double v_s = 0.0, k_eq = 0.0;
      NormalLaws::visit(normal_, [&](auto normal) {
        using N = decltype(normal);
        v_s = N::sticking_velocity(law, R, meff);
        k_eq = N::equilibrium_stiffness(law, R);
      });
      if (impact_velocity <= 0.0) vimp = MAX(vimp, v_s);
      if (k_eq > 0.0) tstuck = jkr::pi * std::sqrt(meff / k_eq);
      if (!(vimp > 0.0) && !(tstuck < HUGE_VAL)) continue;   // nothing moves or holds: nothing to resolve
      const double t =
          vimp > 0.0 ? MIN(jkrflow::stiffness::hertz_collision_time(meff, R, law.E, vimp), tstuck) : tstuck;
      if (t < tmin) {
        tmin = t;
        vused = vimp;
        ti = i;
        tj = j;
      }
    }
  const double dt = update->dt;
  if (tmin < HUGE_VAL && tmin / dt < min_steps && dt != warned_dt && comm->me == 0) {
    error->warning(FLERR, "pair jkr/rolling: time step {:.4g} resolves the shortest collision (types {} {}, "
                   "t_c = {:.4g} at impact velocity {:.4g}) with {:.1f} steps, fewer than min_steps = {:g}: "
                   "use timestep <= {:.4g} (see the doc page's error-against-time-step table)",
                   dt, ti, tj, tmin, vused, tmin / dt, min_steps, tmin / min_steps);
    warned_dt = dt;
  }
}

void PairJKRRolling::compute(int eflag, int vflag)
{
  ev_init(eflag, vflag);
  if (check_overlap) check_initial_overlaps();
  // The feature set is fixed per run at init: a scene without adhesion or damping pays for neither.
  contact::normal::dispatch<NormalLaws>(normal_, any_adhesive, any_damped, [&](auto law, auto damped) {
    eval<decltype(law), decltype(damped)::value>();
  });
}

/* Contacts that start (not yet in the history) deeper than the law's equilibrium overlap (JKR:
   delta(a0) = 1.2114 deltaC; 0 without adhesion) push apart at once: warn, naming the deepest. */

void PairJKRRolling::check_initial_overlaps()
{
  check_overlap = false;
  double **x = atom->x;
  const double *radius = atom->radius;
  const int *type = atom->type;
  int count = 0;
  double worst = 0.0, deepest = 0.0;
  tagint wi = 0, wj = 0, di = 0, dj = 0;
  for (int ii = 0; ii < list->inum; ii++) {
    const int i = list->ilist[ii];
    const int *jlist = list->firstneigh[i];
    const int *touch = fix_history->firstflag[i];
    for (int jj = 0; jj < list->numneigh[i]; jj++) {
      if (touch[jj]) continue;
      const int j = jlist[jj] & NEIGHMASK;
      const double dx = x[i][0] - x[j][0], dy = x[i][1] - x[j][1], dz = x[i][2] - x[j][2];
      const double delta = radius[i] + radius[j] - std::sqrt(dx * dx + dy * dy + dz * dz);
      if (delta <= 0.0) continue;
      const contact::Material &law = materials_[type[i] * ntypes1 + type[j]];
      const double R = radius[i] * radius[j] / (radius[i] + radius[j]);
      double deq = 0.0;
      NormalLaws::visit(normal_, [&](auto normal) { deq = decltype(normal)::equilibrium_overlap(law, R); });
      if (delta <= deq) continue;
      count++;
      const double depth = delta / (radius[i] + radius[j]);
      const double inside = delta / std::min(radius[i], radius[j]);
      if (inside > deepest) {
        deepest = inside;
        di = atom->tag[i];
        dj = atom->tag[j];
      }
      if (depth > worst) {
        worst = depth;
        wi = atom->tag[i];
        wj = atom->tag[j];
      }
    }
  }
  int total = 0;
  MPI_Allreduce(&count, &total, 1, MPI_INT, MPI_SUM, world);
  struct { double v; int rank; } mine = {worst, comm->me}, top;
  MPI_Allreduce(&mine, &top, 1, MPI_DOUBLE_INT, MPI_MAXLOC, world);
  tagint ids[2] = {wi, wj};
  MPI_Bcast(ids, 2, MPI_LMP_TAGINT, top.rank, world);
  // Beyond the smaller radius (the smaller sphere's centre inside the other) the contact laws,
  // which assume an overlap far below the radius, describe nothing: positions, not physics.
  struct { double v; int rank; } deep_mine = {deepest, comm->me}, deep;
  MPI_Allreduce(&deep_mine, &deep, 1, MPI_DOUBLE_INT, MPI_MAXLOC, world);
  if (deep.v > 1.0) {
    tagint dids[2] = {di, dj};
    MPI_Bcast(dids, 2, MPI_LMP_TAGINT, deep.rank, world);
    error->all(FLERR, "pair jkr/rolling: atoms {} and {} start overlapping by {:.3g} of the smaller radius (its "
               "centre inside the other sphere: Hertz and JKR hold for overlaps far below the radius); fix the "
               "initial positions, or exclude pairs that are one body (neigh_modify exclude)", dids[0], dids[1], deep.v);
  }
  if (total > 0 && comm->me == 0)
    error->warning(FLERR, "pair jkr/rolling: {} contacts start deeper than the equilibrium overlap; the deepest, "
                   "atoms {} and {}, overlaps by {:.3g} of r_i + r_j: they will push apart at the first steps",
                   total, ids[0], ids[1], top.v);
}

void PairJKRRolling::non_finite(int i, int j, double delta)
{
  jkrflow::error_one(lmp, FLERR, "pair jkr/rolling: non-finite force or torque between atoms {} and {} at step {} "
             "(overlap {:.6g}): check the time step, the materials and the initial positions",
             atom->tag[i], atom->tag[j], update->ntimestep, delta);
}

template <class NORMAL, bool DAMPED> void PairJKRRolling::eval()
{
  double **x = atom->x, **v = atom->v, **f = atom->f, **omega = atom->omega, **torque = atom->torque;
  const double *radius = atom->radius, *rmass = atom->rmass;
  const int *type = atom->type;
  const int nlocal = atom->nlocal;
  const int newton_pair = force->newton_pair;
  const int inum = list->inum;
  const int *ilist = list->ilist, *numneigh = list->numneigh;
  int **firstneigh = list->firstneigh;
  int **firsttouch = fix_history->firstflag;
  double **firsthistory = fix_history->firstvalue;
  // Setup (run 0, each new run, a restart): contacts form and break, but their time-integrated
  // displacements do not advance (contact::evaluate with dt = 0), as in LAMMPS's granular styles.
  const double dt = update->setupflag ? 0.0 : update->dt;
  const bool want_energy = eflag_either;
  const contact::Material *lawrow;

  contact::Kinematics k;
  contact::Result res;
  for (int ii = 0; ii < inum; ii++) {
    const int i = ilist[ii];
    const double xi = x[i][0], yi = x[i][1], zi = x[i][2], radi = radius[i];
    const int *jlist = firstneigh[i];
    int *touch = firsttouch[i];
    double *history = firsthistory[i];
    lawrow = &materials_[type[i] * ntypes1];

    for (int jj = 0; jj < numneigh[i]; jj++) {
      const int j = jlist[jj] & NEIGHMASK;
      const double delx = xi - x[j][0], dely = yi - x[j][1], delz = zi - x[j][2];
      const double rsq = delx * delx + dely * dely + delz * delz;
      const double radj = radius[j], radsum = radi + radj;
      if (!touch[jj] && rsq >= radsum * radsum) continue;   // apart and never touched

      const double r = std::sqrt(rsq), rinv = 1.0 / r;
      const double mi = rmass[i], mj = rmass[j], msum = mi + mj;
      const double inv = 1.0 / (radsum * msum);        // one division for 1/radsum and 1/msum
      const double inv_radsum = msum * inv;
      k.n[0] = delx * rinv;
      k.n[1] = dely * rinv;
      k.n[2] = delz * rinv;
      k.delta = radsum - r;
      k.R = radi * radj * inv_radsum;
      k.meff = mi * mj * radsum * inv;
      // The contact point divides the line of centres in the ratio of the radii: the lever arms
      // add up to r, so the tangential forces and their torques conserve angular momentum.
      k.ri = radi * r * inv_radsum;
      k.rj = radj * r * inv_radsum;
      for (int c = 0; c < 3; c++) {
        k.v[c] = v[i][c] - v[j][c];
        k.wsum[c] = k.ri * omega[i][c] + k.rj * omega[j][c];
        k.wdiff[c] = omega[i][c] - omega[j][c];
      }
      if (!contact::evaluate<NORMAL, DAMPED>(lawrow[type[j]], k, dt, true, want_energy, touch[jj],
                                             &history[contact::HISTORY_SIZE * jj], res))
        continue;
      if (!std::isfinite(res.f[0] + res.f[1] + res.f[2] + res.ti[0] + res.ti[1] + res.ti[2] + res.tj[0] +
                         res.tj[1] + res.tj[2]))
        non_finite(i, j, k.delta);

      for (int c = 0; c < 3; c++) {
        f[i][c] += res.f[c];
        torque[i][c] += res.ti[c];
      }
      if (newton_pair || j < nlocal)
        for (int c = 0; c < 3; c++) {
          f[j][c] -= res.f[c];
          torque[j][c] += res.tj[c];
        }
      if (evflag)
        ev_tally_xyz(i, j, nlocal, newton_pair, res.energy, 0.0, res.f[0], res.f[1], res.f[2], delx, dely, delz);
    }
  }
}

/* For compute pair/local: the contact's state as the last force computation left it (nothing is
   advanced). svector: elastic normal force, total normal force, tangential force, sliding limit,
   contact radius, rolling torque, overlap. fforce is the total normal force / r. */

double PairJKRRolling::single(int i, int j, int itype, int jtype, double rsq, double, double, double &fforce)
{
  for (int m = 0; m < single_extra; m++) svector[m] = 0.0;
  fforce = 0.0;
  const int *jlist = list->firstneigh[i];
  const int jnum = list->numneigh[i];
  int jj = 0;
  while (jj < jnum && (jlist[jj] & NEIGHMASK) != j) jj++;
  if (jj == jnum) return 0.0;   // not a neighbor of i in the pair's list (i the ghost side)

  double **x = atom->x, **v = atom->v, **omega = atom->omega;
  const double *radius = atom->radius, *rmass = atom->rmass;
  const double r = std::sqrt(rsq), rinv = 1.0 / r;
  contact::Kinematics k;
  for (int c = 0; c < 3; c++) {
    k.n[c] = (x[i][c] - x[j][c]) * rinv;
    k.v[c] = v[i][c] - v[j][c];
    k.wdiff[c] = omega[i][c] - omega[j][c];
  }
  k.delta = radius[i] + radius[j] - r;
  k.R = radius[i] * radius[j] / (radius[i] + radius[j]);
  k.meff = rmass[i] * rmass[j] / (rmass[i] + rmass[j]);
  k.ri = radius[i] * r / (radius[i] + radius[j]);   // lever arms as in eval()
  k.rj = radius[j] * r / (radius[i] + radius[j]);
  for (int c = 0; c < 3; c++) k.wsum[c] = k.ri * omega[i][c] + k.rj * omega[j][c];
  int touch = fix_history->firstflag[i][jj];
  double h[contact::HISTORY_SIZE];
  std::memcpy(h, &fix_history->firstvalue[i][contact::HISTORY_SIZE * jj], sizeof(h));
  contact::Result res;
  bool on = false;
  NormalLaws::visit(normal_, [&](auto normal) {
    on = contact::evaluate<decltype(normal), true>(materials_[itype * ntypes1 + jtype], k, update->dt, false, true,
                                                   touch, h, res);
  });
  if (!on) return 0.0;
  fforce = res.fn * rinv;
  svector[0] = res.fne;
  svector[1] = res.fn;
  svector[2] = res.ft;
  svector[3] = res.flim;
  svector[4] = res.a;
  svector[5] = res.mroll;
  svector[6] = k.delta;
  return res.energy;
}

/* When the pair (i,j) is stored as (j,i) on another rank or after re-neighboring: the
   tangential displacement of i relative to j changes sign; the normal law's slots and
   the rolling displacement (v_r = -R (w_i - w_j) x n is symmetric) do not. */

void PairJKRRolling::transfer_history(JKRFLOW_TRANSFER_HISTORY_ARGS)
{
  for (int m = 0; m < contact::HISTORY_SIZE; m++) target[m] = source[m];
  for (int m = contact::H_SHEAR; m < contact::H_SHEAR + 3; m++) target[m] = -source[m];
}

void PairJKRRolling::write_restart(FILE *fp)
{
  write_restart_settings(fp);
  for (int i = 1; i <= atom->ntypes; i++)
    for (int j = i; j <= atom->ntypes; j++) {
      fwrite(&setflag[i][j], sizeof(int), 1, fp);
      if (setflag[i][j]) fwrite(material[i][j], sizeof(double), Mat::N, fp);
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
        if (me == 0) utils::sfread(FLERR, material[i][j], sizeof(double), Mat::N, fp, nullptr, error);
        MPI_Bcast(material[i][j], Mat::N, MPI_DOUBLE, 0, world);
      }
    }
}

// Settings: a negative version tag, then the values. Version -2 files (before the normal keyword)
// hold four values and used JKR. Files written before the damping keyword start with the
// (positive) stiffness reduction and hold three values: their damping was 2Ea.
static constexpr double SETTINGS_VERSION = -3.0, SETTINGS_VERSION_2 = -2.0;

void PairJKRRolling::write_restart_settings(FILE *fp)
{
  double id = 0.0;
  NormalLaws::visit(normal_, [&](auto normal) { id = decltype(normal)::id; });
  const double s[6] = {SETTINGS_VERSION, reduction, impact_velocity, min_steps, (double) damping_size_, id};
  fwrite(s, sizeof(double), 6, fp);
}

void PairJKRRolling::read_restart_settings(FILE *fp)
{
  double s[6] = {0.0, 0.0, 0.0, 0.0, (double) jkrflow::damping::Size::contact, contact::normal::JKR::id};
  if (comm->me == 0) {
    utils::sfread(FLERR, s, sizeof(double), 1, fp, nullptr, error);
    if (s[0] == SETTINGS_VERSION)
      utils::sfread(FLERR, s + 1, sizeof(double), 5, fp, nullptr, error);
    else if (s[0] == SETTINGS_VERSION_2)
      utils::sfread(FLERR, s + 1, sizeof(double), 4, fp, nullptr, error);
    else if (s[0] > 0.0) {
      s[1] = s[0];
      utils::sfread(FLERR, s + 2, sizeof(double), 2, fp, nullptr, error);
    } else
      error->one(FLERR, "pair jkr/rolling: restart file settings of an unknown version {} (a newer jkrflow?)", s[0]);
  }
  MPI_Bcast(s, 6, MPI_DOUBLE, 0, world);
  reduction = s[1];
  impact_velocity = s[2];
  min_steps = s[3];
  damping_size_ = static_cast<jkrflow::damping::Size>((int) s[4]);
  normal_ = std::isfinite(s[5]) ? NormalLaws::find_id((int) s[5]) : -1;
  if (normal_ < 0) error->all(FLERR, "pair jkr/rolling: restart file names normal law {}, which this jkrflow lacks", s[5]);
  history_law_ = normal_;   // the file's contact histories are this law's
}

void *PairJKRRolling::extract(const char *name, int &dim)
{
  dim = 0;
  if (strcmp(name, "jkrflow_contacts") == 0) return static_cast<jkrflow::ContactGraph *>(this);
  return nullptr;
}

double PairJKRRolling::memory_usage()
{
  return Pair::memory_usage() + (double) ntypes1 * ntypes1 * (Mat::N * sizeof(double) + sizeof(contact::Material));
}
