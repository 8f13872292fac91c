/* ----------------------------------------------------------------------
   jkrflow: fix wall/jkr

   fix ID group wall/jkr E Ew nu nuw e e mu mu gamma g hysteresis h  wall-style args
     wall-style = xplane lo hi | yplane lo hi | zplane lo hi   (lo or hi may be NULL)
                | cylinder dim c1 c2 R   (inside of a cylinder along dim = x, y or z through
                                          (c1, c2) in the other two coordinates, radius R)
   E, nu: the wall's material (E may be "rigid"); e, mu, gamma, hysteresis: the interface. The
   particles' E and nu come from pair_style jkr/rolling (pair_coeff I I), whose stiffness
   reduction applies here too. Effective radius R = r_i, effective mass m_i.
------------------------------------------------------------------------- */

#include "fix_wall_jkr.h"

#include "pair_jkr_rolling.h"

#include "atom_checks.h"
#include "errors.h"
#include "material_input.h"
#include "models/normal_laws.h"

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "force.h"
#include "memory.h"
#include "update.h"
#include "utils.h"

#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;
using namespace FixConst;
namespace contact = jkrflow::contact;
namespace jkr = jkrflow::jkr;
using NormalLaws = jkrflow::contact::normal::Laws;

static int axis_of(char c) { return c == 'x' ? 0 : c == 'y' ? 1 : c == 'z' ? 2 : -1; }

FixWallJKR::FixWallJKR(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), wallstyle(PLANE), axis(0), nwall(0), lo(0.0), hi(0.0), has_lo(false),
    has_hi(false), c1(0.0), c2(0.0), rcyl(0.0), E_wall(-1.0), nu_wall(-2.0), restitution(-1.0), mu(-1.0),
    gamma(-1.0), hysteresis(-1.0), normal_(NormalLaws::find("jkr")), any_adhesive(false), any_damped(false), energy(0.0), size_history(0),
    history(nullptr)
{
  if (!(atom->radius_flag && atom->omega_flag && atom->torque_flag))
    error->all(FLERR, "fix wall/jkr requires atom_style sphere");

  jkrflow::MaterialInput in;
  int iarg = 3;
  bool have_wall = false;
  while (iarg < narg) {
    if (in.read(lmp, "fix wall/jkr", narg, arg, iarg, true)) continue;
    if (strlen(arg[iarg]) == 6 && strcmp(arg[iarg] + 1, "plane") == 0 && axis_of(arg[iarg][0]) >= 0) {
      if (have_wall) error->all(FLERR, "fix wall/jkr: one wall style per fix (use several fixes)");
      if (iarg + 2 >= narg) error->all(FLERR, "fix wall/jkr: {} needs lo and hi (either may be NULL)", arg[iarg]);
      wallstyle = PLANE;
      axis = axis_of(arg[iarg][0]);
      if (strcmp(arg[iarg + 1], "NULL") != 0) { lo = utils::numeric(FLERR, arg[iarg + 1], false, lmp); has_lo = true; }
      if (strcmp(arg[iarg + 2], "NULL") != 0) { hi = utils::numeric(FLERR, arg[iarg + 2], false, lmp); has_hi = true; }
      if (!has_lo && !has_hi) error->all(FLERR, "fix wall/jkr: {} NULL NULL defines no wall", arg[iarg]);
      if (has_lo && has_hi && !(lo < hi)) error->all(FLERR, "fix wall/jkr: {} lo = {} must be below hi = {}", arg[iarg], lo, hi);
      have_wall = true;
      iarg += 3;
    } else if (strcmp(arg[iarg], "cylinder") == 0) {
      if (have_wall) error->all(FLERR, "fix wall/jkr: one wall style per fix (use several fixes)");
      if (iarg + 4 >= narg) error->all(FLERR, "fix wall/jkr: cylinder needs dim c1 c2 radius");
      wallstyle = CYLINDER;
      axis = arg[iarg + 1][1] == '\0' ? axis_of(arg[iarg + 1][0]) : -1;
      if (axis < 0) error->all(FLERR, "fix wall/jkr: cylinder axis {} must be x, y or z", arg[iarg + 1]);
      c1 = utils::numeric(FLERR, arg[iarg + 2], false, lmp);
      c2 = utils::numeric(FLERR, arg[iarg + 3], false, lmp);
      rcyl = utils::numeric(FLERR, arg[iarg + 4], false, lmp);
      if (!(rcyl > 0.0)) error->all(FLERR, "fix wall/jkr: cylinder radius = {} must be > 0", rcyl);
      have_wall = true;
      iarg += 5;
    } else {
      error->all(FLERR, "fix wall/jkr: unknown keyword {} (expected E, nu, e, mu, gamma, hysteresis, "
                 "xplane, yplane, zplane, cylinder)", arg[iarg]);
    }
  }
  if (!have_wall) error->all(FLERR, "fix wall/jkr: no wall given (xplane, yplane, zplane or cylinder)");
  in.check(lmp, "fix wall/jkr", "wall ", true);
  using Mat = jkrflow::MaterialInput;
  E_wall = in.value[Mat::E];
  nu_wall = in.value[Mat::NU];
  restitution = in.value[Mat::RESTITUTION];
  mu = in.value[Mat::MU];
  gamma = in.value[Mat::GAMMA];
  hysteresis = in.value[Mat::HYSTERESIS];

  nwall = wallstyle == CYLINDER ? 1 : (has_lo ? 1 : 0) + (has_hi ? 1 : 0);
  size_history = nwall * PER_WALL;

  scalar_flag = 1;           // elastic energy stored in the wall contacts
  global_freq = 1;
  extscalar = 1;
  energy_global_flag = 1;    // fix_modify energy yes adds it to the potential energy
  restart_peratom = 1;       // the contact history goes into restart files
  create_attribute = 1;

  grow_arrays(atom->nmax);
  atom->add_callback(Atom::GROW);
  atom->add_callback(Atom::RESTART);
  for (int i = 0; i < atom->nlocal; i++) set_arrays(i);
}

FixWallJKR::~FixWallJKR()
{
  if (copymode) return;
  atom->delete_callback(id, Atom::GROW);
  atom->delete_callback(id, Atom::RESTART);
  memory->destroy(history);
}

int FixWallJKR::setmask() { return POST_FORCE; }

void FixWallJKR::init()
{
  jkrflow::warn_if_empty(lmp, "fix wall/jkr", igroup, warned_empty);
  auto *pair = dynamic_cast<PairJKRRolling *>(force->pair);
  if (!pair)
    error->all(FLERR, "fix wall/jkr requires pair_style jkr/rolling (it gives the particles' E and nu)");
  const int nt = atom->ntypes;
  normal_ = pair->normal_law();
  materials_.assign(nt + 1, contact::Material());
  any_adhesive = any_damped = false;
  for (int t = 1; t <= nt; t++) {
    if (!pair->has_material(t))
      error->all(FLERR, "fix wall/jkr: type {} has no pair_coeff {} {} (its E and nu are needed)", t, t, t);
    // A rigid wall (E = inf) adds nothing to 1/E* and 1/G*.
    materials_[t] = contact::make_material(pair->youngs_modulus(t), pair->poisson_ratio(t), E_wall, nu_wall,
                                           restitution, mu, gamma, hysteresis, pair->stiffness_reduction(),
                                           pair->damping_size());
    any_adhesive |= materials_[t].gamma > 0.0;
    any_damped |= materials_[t].beta != 0.0;
  }
  NormalLaws::visit(normal_, [&](auto normal) {
    if (!decltype(normal)::adhesive && gamma > 0.0 && comm->me == 0 && !warned_unused_gamma) {
      error->warning(FLERR, "fix wall/jkr {}: the pair style's normal {} has no adhesion: gamma = {:g} is not used",
                     id, decltype(normal)::name, gamma);
      warned_unused_gamma = true;
    }
  });
}

double FixWallJKR::wall_distance(int w, const double *x, double *n) const
{
  n[0] = n[1] = n[2] = 0.0;
  if (wallstyle == PLANE) {
    if (w == 0 && has_lo) {
      n[axis] = 1.0;
      return x[axis] - lo;
    }
    n[axis] = -1.0;
    return hi - x[axis];
  }
  // c1, c2 are the other two coordinates in x, y, z order, as for LAMMPS's region cylinder.
  const int a1 = axis == 0 ? 1 : 0, a2 = axis == 2 ? 1 : 2;
  const double d1 = x[a1] - c1, d2 = x[a2] - c2;
  const double rho = std::sqrt(d1 * d1 + d2 * d2);
  if (rho == 0.0) return rcyl;   // on the axis: the normal is arbitrary, the distance is R
  n[a1] = -d1 / rho;
  n[a2] = -d2 / rho;
  return rcyl - rho;
}

/* At the start of a run: an atom whose centre is on or beyond the wall is an error (its contact
   has no meaning); one that starts deeper than the law's equilibrium overlap gets a warning. */

void FixWallJKR::check_start()
{
  double **x = atom->x;
  const double *radius = atom->radius;
  int deep = 0;
  tagint beyond = 0;
  for (int i = 0; i < atom->nlocal; i++) {
    if (!(atom->mask[i] & groupbit)) continue;
    for (int w = 0; w < nwall; w++) {
      double n[3];
      const double dist = wall_distance(w, x[i], n);
      if (!(dist > 0.0)) beyond = MAX(beyond, atom->tag[i]);
      const double delta = radius[i] - dist;
      const contact::Material &law = materials_[atom->type[i]];
      double deq = 0.0;
      NormalLaws::visit(normal_, [&](auto normal) { deq = decltype(normal)::equilibrium_overlap(law, radius[i]); });
      if (history[i][w * PER_WALL] == 0.0 && delta > deq) deep++;
    }
  }
  tagint worst = 0;
  MPI_Allreduce(&beyond, &worst, 1, MPI_LMP_TAGINT, MPI_MAX, world);
  if (worst > 0)
    error->all(FLERR, "fix wall/jkr {}: atom {} has its centre on or beyond the wall: place the atoms inside", id, worst);
  int total = 0;
  MPI_Allreduce(&deep, &total, 1, MPI_INT, MPI_SUM, world);
  if (total > 0 && comm->me == 0)
    error->warning(FLERR, "fix wall/jkr {}: {} atoms start deeper in the wall than the equilibrium overlap: "
                   "they will be pushed off at the first steps", id, total);
}

void FixWallJKR::setup(int vflag)
{
  jkrflow::check_atoms(lmp, "fix wall/jkr", groupbit);
  check_start();
  post_force(vflag);
}

void FixWallJKR::post_force(int)
{
  energy = 0.0;
  // The pair style's normal law; a scene without adhesion or damping pays for neither.
  contact::normal::dispatch<NormalLaws>(normal_, any_adhesive, any_damped, [&](auto law, auto damped) {
    eval<decltype(law), decltype(damped)::value>();
  });
}

template <class NORMAL, bool DAMPED> void FixWallJKR::eval()
{
  double **x = atom->x, **v = atom->v, **f = atom->f, **omega = atom->omega, **torque = atom->torque;
  const double *radius = atom->radius, *rmass = atom->rmass;
  const int *mask = atom->mask, *type = atom->type;
  const double dt = update->setupflag ? 0.0 : update->dt;   // setup: no slip advance (pair jkr/rolling)
  contact::Kinematics k;
  contact::Result res;
  double e = 0.0;
  for (int i = 0; i < atom->nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    for (int w = 0; w < nwall; w++) {
      double *hw = &history[i][w * PER_WALL];
      const double dist = wall_distance(w, x[i], k.n);
      const double delta = radius[i] - dist;
      if (hw[0] == 0.0 && delta < 0.0) continue;   // apart and not in contact
      if (!(dist > 0.0))
        jkrflow::error_one(lmp, FLERR, "fix wall/jkr {}: atom {} passed through the wall at step {} (distance {:.6g}): "
                   "the time step is too large for its speed", id, atom->tag[i], update->ntimestep, dist);
      k.delta = delta;
      k.R = radius[i];
      k.meff = rmass[i];
      k.ri = dist;                                  // the contact point is on the wall
      k.rj = 0.0;
      for (int c = 0; c < 3; c++) {
        k.v[c] = v[i][c];
        k.wsum[c] = dist * omega[i][c];
        k.wdiff[c] = omega[i][c];
      }
      int touch = hw[0] != 0.0;
      const bool on = contact::evaluate<NORMAL, DAMPED>(materials_[type[i]], k, dt, true, true, touch, hw + 1, res);
      hw[0] = touch;
      if (!on) continue;
      if (!std::isfinite(res.f[0] + res.f[1] + res.f[2] + res.ti[0] + res.ti[1] + res.ti[2]))
        jkrflow::error_one(lmp, FLERR, "fix wall/jkr {}: non-finite force or torque on atom {} at step {} (overlap {:.6g}): "
                   "check the time step and the materials", id, atom->tag[i], update->ntimestep, delta);
      for (int c = 0; c < 3; c++) {
        f[i][c] += res.f[c];
        torque[i][c] += res.ti[c];
      }
      e += res.energy;
    }
  }
  energy = e;
}

double FixWallJKR::compute_scalar()
{
  double all = 0.0;
  MPI_Allreduce(&energy, &all, 1, MPI_DOUBLE, MPI_SUM, world);
  return all;
}

void *FixWallJKR::extract(const char *name, int &dim)
{
  dim = 0;
  if (strcmp(name, "jkrflow_wall_touches") == 0) return static_cast<jkrflow::WallTouches *>(this);
  return nullptr;
}

double FixWallJKR::memory_usage() { return (double) atom->nmax * size_history * sizeof(double); }

void FixWallJKR::grow_arrays(int nmax) { memory->grow(history, nmax, size_history, "wall/jkr:history"); }

void FixWallJKR::copy_arrays(int i, int j, int)
{
  for (int m = 0; m < size_history; m++) history[j][m] = history[i][m];
}

void FixWallJKR::set_arrays(int i)
{
  for (int m = 0; m < size_history; m++) history[i][m] = 0.0;
}

int FixWallJKR::pack_exchange(int i, double *buf)
{
  for (int m = 0; m < size_history; m++) buf[m] = history[i][m];
  return size_history;
}

int FixWallJKR::unpack_exchange(int nlocal, double *buf)
{
  for (int m = 0; m < size_history; m++) history[nlocal][m] = buf[m];
  return size_history;
}

// Restart: buf[0] is the count of this fix's values (+1), the convention other fixes rely on.
int FixWallJKR::pack_restart(int i, double *buf)
{
  buf[0] = size_history + 1;
  for (int m = 0; m < size_history; m++) buf[m + 1] = history[i][m];
  return size_history + 1;
}

void FixWallJKR::unpack_restart(int nlocal, int nth)
{
  double **extra = atom->extra;
  int m = 0;
  for (int i = 0; i < nth; i++) m += static_cast<int>(extra[nlocal][m]);
  m++;
  for (int k = 0; k < size_history; k++) history[nlocal][k] = extra[nlocal][m++];
}

int FixWallJKR::size_restart(int) { return size_history + 1; }

int FixWallJKR::maxsize_restart() { return size_history + 1; }
