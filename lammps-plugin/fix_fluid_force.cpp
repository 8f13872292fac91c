/* ----------------------------------------------------------------------
   jkrflow: fix fluid/force

   fix ID group fluid/force rho RHO mu MU keyword value ...
     drag bso | schiller_naumann | stokes | none      (default bso)
     lift_shear yes | no, lift_rotation yes | no      (default yes, yes)
     torque yes | no                                  (default yes)
     field uniform Ux Uy Uz | shear G y0 | poiseuille Ub R c1 c2 | turbulent_pipe Ub R c1 c2
           | fix ID      (a fix whose per-atom array holds u_f(3) omega_f(3) alpha_f per atom)
     alpha A            (fluid volume fraction of a prescribed field; default 1)
     dt_fraction f      (warn when dt > f * the shortest response time; default 0.1)
     coeff_tol t        (keep a particle's lift and torque coefficients while |w|^2, |omega_f|^2,
                         |Omega|^2 stay within a relative t of those they were computed at; default 1e-2, 0: at every change)
     buoyancy gx gy gz  (add the Archimedes force -rho_f V_p g; default none)
     drag_integration explicit | exponential
                        (Verlet's kick of the force, stable for dt < 2 tau_p; or the relaxation
                         solved exactly over the step, stable at any dt/tau_p; default explicit)
------------------------------------------------------------------------- */

#include "fix_fluid_force.h"

#include "jkrflow/coupler/layout.h"

#include "models/lift.h"

#include "atom_checks.h"
#include "errors.h"

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "force.h"
#include "memory.h"
#include "modify.h"
#include "update.h"
#include "utils.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>

using namespace LAMMPS_NS;
namespace cpl = jkrflow::coupler;
using namespace FixConst;
namespace drag = jkrflow::drag;
namespace lift = jkrflow::lift;
namespace field = jkrflow::field;
namespace fluid = jkrflow::fluid;
using fluid::Drag;

static bool yes_no(LAMMPS *lmp, const char *key, const char *value)
{
  if (strcmp(value, "yes") == 0) return true;
  if (strcmp(value, "no") == 0) return false;
  lmp->error->all(FLERR, "fix fluid/force: {} must be yes or no, not {}", key, value);
  return false;
}

FixFluidForce::FixFluidForce(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), rho_f(-1.0), mu(-1.0), nu(0.0), drag_law(Drag::bso), lift_shear(true), lift_rotation(true),
    fluid_torque(true), prescribed(true), alpha_prescribed(1.0), source_id(nullptr), source(nullptr),
    dt_fraction(0.1), integration(jkrflow::drag::Integration::explicit_verlet), buoyancy(false), fsum(nullptr), restored(false), computed(false), kept(nullptr), coeff_tol(1e-2), keep_restored_coefficients(false), nrefresh(0.0), nlift(0.0), nsum(0), warned_re(false), first_step(true), in_setup(false),
    re_max_local(0.0), warned_order(false)
{
  gravity[0] = gravity[1] = gravity[2] = 0.0;
  if (!atom->radius_flag || !atom->rmass_flag || !atom->omega_flag || !atom->torque_flag)
    error->all(FLERR, "fix fluid/force requires atom attributes radius, rmass, omega and torque (atom_style sphere)");
  bool have_field = false;
  auto need = [&](int iarg, int n) {
    if (iarg + n >= narg) error->all(FLERR, "fix fluid/force: {} needs {} value(s)", arg[iarg], n);
  };
  auto num = [&](int k) { return utils::numeric(FLERR, arg[k], false, lmp); };
  int iarg = 3;
  while (iarg < narg) {
    const char *key = arg[iarg];
    if (strcmp(key, "rho") == 0) { need(iarg, 1); rho_f = num(iarg + 1); iarg += 2; }
    else if (strcmp(key, "mu") == 0) { need(iarg, 1); mu = num(iarg + 1); iarg += 2; }
    else if (strcmp(key, "drag") == 0) {
      need(iarg, 1);
      const char *v = arg[iarg + 1];
      if (const fluid::DragLaw *law = fluid::find_drag_law(v)) drag_law = law->kind;
      else error->all(FLERR, "fix fluid/force: unknown drag law {} (expected {})", v, fluid::drag_law_names());
      iarg += 2;
    } else if (strcmp(key, "lift_shear") == 0) { need(iarg, 1); lift_shear = yes_no(lmp, key, arg[iarg + 1]); iarg += 2; }
    else if (strcmp(key, "lift_rotation") == 0) { need(iarg, 1); lift_rotation = yes_no(lmp, key, arg[iarg + 1]); iarg += 2; }
    else if (strcmp(key, "torque") == 0) { need(iarg, 1); fluid_torque = yes_no(lmp, key, arg[iarg + 1]); iarg += 2; }
    else if (strcmp(key, "alpha") == 0) {
      need(iarg, 1);
      alpha_prescribed = num(iarg + 1);
      if (!(alpha_prescribed > 0.0 && alpha_prescribed <= 1.0))
        error->all(FLERR, "fix fluid/force: fluid volume fraction alpha = {} must be in (0, 1]", alpha_prescribed);
      iarg += 2;
    } else if (strcmp(key, "dt_fraction") == 0) {
      need(iarg, 1);
      dt_fraction = num(iarg + 1);
      if (!(dt_fraction > 0.0)) error->all(FLERR, "fix fluid/force: dt_fraction = {} must be > 0", dt_fraction);
      iarg += 2;
    } else if (strcmp(key, "drag_integration") == 0) {
      need(iarg, 1);
      const char *v = arg[iarg + 1];
      if (strcmp(v, "explicit") == 0) integration = drag::Integration::explicit_verlet;
      else if (strcmp(v, "exponential") == 0) integration = drag::Integration::exponential;
      else error->all(FLERR, "fix fluid/force: unknown drag_integration {} (expected explicit or exponential)", v);
      iarg += 2;
    } else if (strcmp(key, "coeff_tol") == 0) {
      need(iarg, 1);
      coeff_tol = num(iarg + 1);
      if (!(coeff_tol >= 0.0 && coeff_tol <= 0.1))
        error->all(FLERR, "fix fluid/force: coeff_tol = {} must be in [0, 0.1] (a relative change of the squared "
                   "slip, vorticity and relative spin; 0 recomputes the lift and torque coefficients at every change)", coeff_tol);
      iarg += 2;
    } else if (strcmp(key, "buoyancy") == 0) {
      need(iarg, 3);
      buoyancy = true;
      for (int c = 0; c < 3; c++) gravity[c] = num(iarg + 1 + c);
      iarg += 4;
    } else if (strcmp(key, "field") == 0) {
      need(iarg, 1);
      const char *kind = arg[iarg + 1];
      have_field = true;
      if (strcmp(kind, "uniform") == 0) {
        need(iarg + 1, 3);
        field.kind = field::Kind::uniform;
        for (int c = 0; c < 3; c++) field.U[c] = num(iarg + 2 + c);
        iarg += 5;
      } else if (strcmp(kind, "shear") == 0) {
        need(iarg + 1, 2);
        field.kind = field::Kind::shear;
        field.G = num(iarg + 2);
        field.y0 = num(iarg + 3);
        iarg += 4;
      } else if (strcmp(kind, "poiseuille") == 0 || strcmp(kind, "turbulent_pipe") == 0) {
        need(iarg + 1, 4);
        field.kind = strcmp(kind, "poiseuille") == 0 ? field::Kind::poiseuille : field::Kind::turbulent_pipe;
        field.Ub = num(iarg + 2);
        field.R = num(iarg + 3);
        field.c1 = num(iarg + 4);
        field.c2 = num(iarg + 5);
        if (!(field.R > 0.0)) error->all(FLERR, "fix fluid/force: pipe radius R = {} must be > 0", field.R);
        iarg += 6;
      } else if (strcmp(kind, "fix") == 0) {
        need(iarg + 1, 1);
        prescribed = false;
        source_id = utils::strdup(arg[iarg + 2]);
        iarg += 3;
      } else {
        error->all(FLERR, "fix fluid/force: unknown field {} (expected uniform, shear, poiseuille, turbulent_pipe, fix)", kind);
      }
    } else {
      error->all(FLERR, "fix fluid/force: unknown keyword {} (expected rho, mu, drag, lift_shear, lift_rotation, "
                 "torque, field, alpha, dt_fraction, coeff_tol, buoyancy, drag_integration)", key);
    }
  }
  if (rho_f < 0.0 && mu < 0.0) error->all(FLERR, "fix fluid/force: missing fluid density 'rho' and viscosity 'mu'");
  if (!(rho_f > 0.0)) error->all(FLERR, "fix fluid/force: fluid density rho = {} must be > 0 (missing 'rho'?)", rho_f);
  if (!(mu > 0.0)) error->all(FLERR, "fix fluid/force: dynamic viscosity mu = {} must be > 0 (missing 'mu'?)", mu);
  if (!have_field) error->all(FLERR, "fix fluid/force: missing 'field' (uniform, shear, poiseuille, turbulent_pipe or fix ID)");
  nu = mu / rho_f;
  if (prescribed && field.kind == field::Kind::turbulent_pipe) {
    field.nu = nu;
    field.utau = field::blasius_friction_velocity(field.Ub, 2.0 * field.R, nu);
  }
  bso_prescribed = drag::bso_coefficients(1.0 - alpha_prescribed);

  peratom_flag = 1;
  size_peratom_cols = NCOLS;
  peratom_freq = 1;
  vector_flag = 1;          // the fluid force on the group
  size_vector = 4;          // and the share of lift/torque particle-steps that recomputed the coefficients
  global_freq = 1;
  extvector = -1;           // the force is extensive, the share not
  extlist = new int[4]{1, 1, 1, 0};
  create_attribute = 1;     // atoms created later start with empty sums (set_arrays)
  restart_global = 1;       // the interval's step count
  restart_peratom = 1;      // the last force, torque and k, the interval sums and the kept coefficients
  maxexchange = NCOLS + NSUM + NCACHE;
  total[0] = total[1] = total[2] = 0.0;

  array_atom = nullptr;
  grow_arrays(atom->nmax);
  atom->add_callback(Atom::GROW);
  for (int i = 0; i < atom->nlocal; i++)
    for (int m = 0; m < NCOLS; m++) array_atom[i][m] = 0.0;
  atom->add_callback(Atom::RESTART);
  for (int i = 0; i < atom->nlocal; i++) {
    for (int m = 0; m < NSUM; m++) fsum[i][m] = 0.0;
    kept[i] = fluid::Kept();
  }
}

FixFluidForce::~FixFluidForce()
{
  if (copymode) return;
  atom->delete_callback(id, Atom::GROW);
  atom->delete_callback(id, Atom::RESTART);
  memory->destroy(array_atom);
  memory->destroy(fsum);
  memory->destroy(kept);
  delete[] source_id;
  delete[] extlist;
}

int FixFluidForce::setmask() { return POST_FORCE; }

void FixFluidForce::init()
{
  jkrflow::warn_if_empty(lmp, "fix fluid/force", igroup, warned_empty);
  if (!prescribed) {
    const int ifix = modify->find_fix(source_id);
    if (ifix < 0) error->all(FLERR, "fix fluid/force: fluid-sample fix {} does not exist", source_id);
    source = modify->fix[ifix];
    if (!source->peratom_flag || source->size_peratom_cols < cpl::sample_columns)
      error->all(FLERR, "fix fluid/force: fix {} must have a per-atom array of at least {} columns "
                 "(u_f, omega_f, alpha_f)", source_id, (int) cpl::sample_columns);
  }
  if (integration == drag::Integration::exponential) check_force_order();
  if (prescribed && field.kind == field::Kind::turbulent_pipe && comm->me == 0) {
    // The mean profile's bulk velocity, by the midpoint rule over the cross-section.
    const int n = 4000;
    double q = 0.0;
    for (int k = 0; k < n; k++) {
      const double r = (k + 0.5) / n * field.R;
      const double yp = (field.R - r) * field.utau / nu;
      q += field.utau * field::reichardt(yp) * 2.0 * r * (field.R / n);
    }
    utils::logmesg(lmp, "fix fluid/force: turbulent pipe profile Re = {:.6g}, u_tau = {:.6g} (Blasius), "
                   "Re_tau = {:.6g}, bulk velocity of the profile {:.6g} (Ub = {:.6g})\n",
                   2.0 * field.R * field.Ub / nu, field.utau, field.utau * field.R / nu, q / (field.R * field.R), field.Ub);
  }
}

/* Integrated explicitly, the drag and the fluid torque are unstable at a time step of twice the
   shortest response time or more (an error) and inaccurate above dt_fraction of it (a warning).
   The exponential scheme is stable at any step: it only reports the ratio. */

void FixFluidForce::check_time_step()
{
  const double *radius = atom->radius, *rmass = atom->rmass;
  double tmin = HUGE_VAL;
  // drag relative to Stokes at zero slip (fluid_force.h's table); a coupled sample: at alpha_f = 1
  const double factor = fluid::drag_law(drag_law).zero_slip_factor(prescribed ? alpha_prescribed : 1.0);
  for (int i = 0; i < atom->nlocal; i++) {
    if (!(atom->mask[i] & groupbit)) continue;
    const double d = 2.0 * radius[i];
    const double rho_p = rmass[i] / (jkrflow::lift::pi / 6.0 * d * d * d);
    double t = HUGE_VAL;
    if (factor > 0.0) t = rho_p * d * d / (18.0 * mu * factor);
    if (fluid_torque) t = MIN(t, rho_p * d * d / (60.0 * mu));
    tmin = MIN(tmin, t);
  }
  double all;
  MPI_Allreduce(&tmin, &all, 1, MPI_DOUBLE, MPI_MIN, world);
  if (!(all < HUGE_VAL)) return;
  const double dt = update->dt;
  if (integration == drag::Integration::exponential) {
    if (comm->me == 0)
      utils::logmesg(lmp, "fix fluid/force: drag integrated exponentially: time step {:.4g} = {:.4g} of the shortest "
                     "particle response time {:.4g}\n", dt, dt / all, all);
    return;
  }
  if (dt >= 2.0 * all)
    error->all(FLERR, "fix fluid/force: time step {:.4g} is at least twice the shortest particle response time "
               "{:.4g} (rho_p d^2/(18 mu), or /(60 mu) for the spin): the explicit drag is unstable; use "
               "drag_integration exponential or timestep <= {:.4g}", dt, all, dt_fraction * all);
  if (dt > dt_fraction * all && comm->me == 0)
    error->warning(FLERR, "fix fluid/force: time step {:.4g} exceeds {:g} of the shortest particle response time "
                   "{:.4g}: the drag relaxation is resolved with only {:.1f} steps", dt, dt_fraction, all, all / dt);
}

// The interval average is the momentum the fluid force handed to each particle over the interval,
// divided by the interval: with velocity Verlet a force computed at step k kicks half at the end of
// step k and half at the start of step k+1, so the average over steps 1..N is
// (F_0/2 + F_1 + ... + F_{N-1} + F_N/2) / N and m (v_N - v_0) = N dt F_avg exactly. A run's setup
// force opens an interval (its half counts) unless an interval is under way (a run continues).
void FixFluidForce::setup(int vflag)
{
  jkrflow::check_atoms(lmp, "fix fluid/force", groupbit);
  check_time_step();
  first_step = true;
  nrefresh = nlift = 0.0;
  if (restored) {
    // The first setup after read_restart: the force of the step the restart was written at (at the
    // half-step velocity) kicks the first half step, as in the unsplit run; recomputing it at the
    // full-step velocity would not. The interval sums are the stored ones.
    restored = false;
    double **f = atom->f, **torque = atom->torque;
    double tot[3] = {0.0, 0.0, 0.0};
    for (int i = 0; i < atom->nlocal; i++) {
      if (!(atom->mask[i] & groupbit)) continue;
      for (int c = 0; c < 3; c++) {
        f[i][c] += array_atom[i][FX + c];
        torque[i][c] += array_atom[i][TQ + c];
        tot[c] += array_atom[i][FX + c];
      }
    }
    for (int c = 0; c < 3; c++) total[c] = tot[c];
    return;
  }
  in_setup = true;
  post_force(vflag);
  in_setup = false;
}

void FixFluidForce::post_force(int)
{
  computed = true;
  switch (drag_law) {
    case Drag::none: eval_drag<Drag::none>(); break;
    case Drag::stokes: eval_drag<Drag::stokes>(); break;
    case Drag::schiller_naumann: eval_drag<Drag::schiller_naumann>(); break;
    default: eval_drag<Drag::bso>(); break;
  }
  if (integration == drag::Integration::exponential) relax_exponential();
  if (!in_setup) nsum++;
  // The largest Re_p since the last check against the lift fits' bound: one reduction every
  // RE_CHECK_EVERY steps (and at the first step of a run) until it has warned.
  if ((lift_shear || lift_rotation) && !warned_re && (first_step || update->ntimestep % RE_CHECK_EVERY == 0)) {
    first_step = false;
    double all = 0.0;
    MPI_Allreduce(&re_max_local, &all, 1, MPI_DOUBLE, MPI_MAX, world);
    if (all > lift::Re_max) {
      warned_re = true;
      if (comm->me == 0)
        error->warning(FLERR, "fix fluid/force: particle Reynolds number {:.4g} exceeds {:g}, the validity of the "
                       "Loth-Dorgan lift fits (step {}); the lift coefficients are held at their Re_p = {:g} values",
                       all, lift::Re_max, update->ntimestep, lift::Re_max);
    }
    re_max_local = 0.0;
  }
}

// One loop per combination of drag law, sample source, lift/torque on or off and step or setup:
// the branches that do not vary within a step are resolved at compile time, so the loop body a
// coupled run executes holds only its own work (fewer instructions and spills, more iterations in
// flight).
template <Drag DRAG, bool SRC, bool LIFT> void FixFluidForce::eval_in()
{
  if (in_setup) eval<DRAG, SRC, LIFT, false>();
  else eval<DRAG, SRC, LIFT, true>();
}

template <Drag DRAG> void FixFluidForce::eval_drag()
{
  const bool any_lift = uses_vorticity();   // every lift and torque term reads omega_f
  if (prescribed) any_lift ? eval_in<DRAG, false, true>() : eval_in<DRAG, false, false>();
  else any_lift ? eval_in<DRAG, true, true>() : eval_in<DRAG, true, false>();
}

template <Drag DRAG, bool SRC, bool LIFT, bool STEP> void FixFluidForce::eval()
{
  double **x = atom->x, **v = atom->v, **f = atom->f, **omega = atom->omega, **torque = atom->torque;
  const double *radius = atom->radius;
  const int *mask = atom->mask;
  const int nlocal = atom->nlocal;
  double **src = SRC ? source->array_atom : nullptr;
  double **out = array_atom, **sum = fsum;
  double tot[3] = {0.0, 0.0, 0.0}, ttot = 0.0, re_max = 0.0;
  // Members in locals: the stores into f[][] could alias them, which would make the compiler reload
  // them every iteration.
  fluid::Fluid fl(rho_f, mu);
  fl.shear = lift_shear;
  fl.rotation = lift_rotation;
  fl.torque = fluid_torque;
  fl.coeff_tol = coeff_tol;
  fl.buoyancy = buoyancy;
  for (int c = 0; c < 3; c++) fl.g[c] = gravity[c];
  const double alpha_p = alpha_prescribed;
  fluid::Kept *const kp = kept;
  // A prescribed field has one alpha_f, so one set of BSO coefficients for every particle.
  const drag::BSO bso_p = bso_prescribed;
  const drag::BSO *const bso_fixed = SRC ? nullptr : &bso_p;
  const int groupbit_ = groupbit;
  long refreshed = 0, lifted = 0;
  // A step adds its force to the interval sums. setup() of a fresh interval (open 1): the half of
  // this force that kicks in the interval's first step; setup() within an interval (open 0): the
  // force is the last one already counted.
  int open;
  double inv_n;
  interval_weights(STEP, open, inv_n);

  for (int i = 0; i < nlocal; i++) {
    if (!(mask[i] & groupbit_)) continue;
    fluid::Result r;
    double F[3], T[3];
    fluid::Sample smp;
    if (SRC) {
      // Copied into locals: read in place, the row could alias the stores below for the compiler.
      const double *s = src[i];
      for (int c = 0; c < 3; c++) {
        smp.u[c] = s[cpl::col_u + c];
        smp.omega[c] = s[cpl::col_omega + c];
      }
      smp.alpha = s[cpl::col_alpha];
      if (!(smp.alpha > 0.0 && smp.alpha <= 1.0)) bad_alpha(i, smp.alpha);
    } else {
      field::sample(field, x[i], smp.u, smp.omega);
      smp.alpha = alpha_p;
    }
    fluid::force<DRAG, LIFT>(fl, smp, 2.0 * radius[i], v[i], omega[i], bso_fixed, kp[i], F, T, r);
    if (LIFT) {
      re_max = std::max(re_max, r.Re_p);
      refreshed += r.refreshed;
      lifted++;
    }
    const double k = r.k;

    double *o = out[i], *sm = sum[i];
    for (int c = 0; c < 3; c++) {
      // A run that continues an interval: its setup force (at the full-step velocity) gives the
      // next step's first half kick instead of the last step's force: swap that half.
      if (open == 0) sm[c] += 0.5 * (F[c] - o[FX + c]);
      else if (open == 1) sm[c] = 0.5 * F[c];
      else sm[c] += F[c];
      f[i][c] += F[c];
      o[FX + c] = F[c];
      o[AVG + c] = (sm[c] - 0.5 * F[c]) * inv_n;
      tot[c] += F[c];
    }
    if (LIFT) {
      for (int c = 0; c < 3; c++) {
        torque[i][c] += T[c];
        o[TQ + c] = T[c];
      }
      ttot += T[0] + T[1] + T[2];
    } else {
      for (int c = 0; c < 3; c++) o[TQ + c] = 0.0;   // (a restart file's torque is not this fix's)
    }
    // The drag coefficient is averaged with the same weights as the force.
    if (open == 0) sm[3] += 0.5 * (k - o[K]);
    else if (open == 1) sm[3] = 0.5 * k;
    else sm[3] += k;
    o[K] = k;
    o[KAVG] = (sm[3] - 0.5 * k) * inv_n;
  }
  // One test of the sums instead of one per atom: a NaN or an infinity in any force or torque
  // reaches them; then the atom is looked up (finite forces whose sum overflows find none).
  if (!std::isfinite(tot[0] + tot[1] + tot[2] + ttot)) report_non_finite();
  for (int c = 0; c < 3; c++) total[c] = tot[c];
  nrefresh += refreshed;
  nlift += lifted;
  if (LIFT) re_max_local = MAX(re_max_local, re_max);
}

// How this force enters the interval sums: a step adds it (open 2); setup() of a fresh interval
// (open 1) counts the half that kicks in the interval's first step; setup() within an interval
// (open 0) swaps it for the last step's second half. inv_n: 1 / the steps the average is over.
void FixFluidForce::interval_weights(bool step, int &open, double &inv_n) const
{
  open = step ? 2 : (nsum == 0 ? 1 : 0);
  inv_n = step ? 1.0 / (nsum + 1) : (nsum > 0 ? 1.0 / nsum : 0.0);
}

// drag_integration exponential (models/drag_integration.h): scale each particle's total force by
// phi(dt k/m) and its total torque by phi(dt c_t/I), with what the other styles put in f and torque
// before this fix; the fluid force and torque become the difference, which is what the interval
// sums (and so the fluid) receive. setup()'s force kicks only the half step before the first drift:
// it relaxes over dt/2.
void FixFluidForce::relax_exponential()
{
  double **f = atom->f, **torque = atom->torque, **out = array_atom, **sum = fsum;
  const double *rmass = atom->rmass, *radius = atom->radius;
  const int *mask = atom->mask;
  const double dt = (in_setup ? 0.5 * update->dt : update->dt) * force->ftm2v;   // (dt F/m is a velocity)
  const bool spin = fluid_torque;
  int open;
  double inv_n;
  interval_weights(!in_setup, open, inv_n);
  const double w = open == 2 ? 1.0 : 0.5;   // the weight this force has in the sums
  for (int i = 0; i < atom->nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    double *o = out[i], *sm = sum[i];
    const double phi = drag::relaxation_factor(dt * o[K] / rmass[i]);
    for (int c = 0; c < 3; c++) {
      const double F = o[FX + c], all = f[i][c];
      const double Fe = drag::exponential_fluid_force(phi, F, all);
      f[i][c] = phi * all;
      sm[c] += w * (Fe - F);
      o[FX + c] = Fe;
      o[AVG + c] = (sm[c] - 0.5 * Fe) * inv_n;
      total[c] += Fe - F;
    }
    if (spin) {
      const double r = radius[i];
      const double inertia = 0.4 * rmass[i] * r * r;   // a solid sphere, as fix nve/sphere
      const double phi_r = drag::relaxation_factor(dt * kept[i].lift.torque / inertia);
      for (int c = 0; c < 3; c++) {
        const double T = o[TQ + c], all = torque[i][c];
        torque[i][c] = phi_r * all;
        o[TQ + c] = drag::exponential_fluid_force(phi_r, T, all);
      }
    }
  }
}

// The exponential scheme scales the total force, so every other force must be in f when this fix
// runs: a fix that adds its force later (post_force fixes run in the order they are defined) would
// be kicked unscaled.
void FixFluidForce::check_force_order()
{
  if (warned_order) return;
  int me = -1;
  for (int j = 0; j < modify->nfix; j++) {
    if (modify->fix[j] == this) { me = j; continue; }
    if (me < 0 || !(modify->fmask[j] & POST_FORCE)) continue;
    warned_order = true;
    if (comm->me == 0)
      error->warning(FLERR, "fix fluid/force: fix {} ({}) is defined after fix {} and adds its force later: with "
                     "drag_integration exponential its force is not part of the relaxation; define fix {} after it",
                     modify->fix[j]->id, modify->fix[j]->style, id, id);
  }
}

void FixFluidForce::bad_alpha(int i, double alpha)
{
  jkrflow::error_one(lmp, FLERR, "fix fluid/force: fluid volume fraction {} at atom {} from fix {} is outside (0, 1]",
                     alpha, atom->tag[i], source_id);
}

// The first atom of the group whose force or torque this step is not finite, with its slip.
void FixFluidForce::report_non_finite()
{
  double **out = array_atom;
  for (int i = 0; i < atom->nlocal; i++) {
    if (!(atom->mask[i] & groupbit)) continue;
    double s = 0.0;
    for (int c = 0; c < 3; c++) s += out[i][FX + c] + out[i][TQ + c];
    if (std::isfinite(s)) continue;
    double u[3], om[3];
    if (prescribed) {
      field::sample(field, atom->x[i], u, om);
    } else {
      for (int c = 0; c < 3; c++) u[c] = source->array_atom[i][cpl::col_u + c];
    }
    const double *vi = atom->v[i];
    jkrflow::error_one(lmp, FLERR, "fix fluid/force: non-finite fluid force or torque on atom {} at step {} (slip {} {} {})",
                       atom->tag[i], update->ntimestep, u[0] - vi[0], u[1] - vi[1], u[2] - vi[2]);
  }
}

void FixFluidForce::reset_average()
{
  nsum = 0;
  double **out = array_atom;
  for (int i = 0; i < atom->nlocal; i++) {   // the last force's second half kicks in the new interval
    for (int c = 0; c < 3; c++) fsum[i][c] = 0.5 * out[i][FX + c];
    fsum[i][3] = 0.5 * out[i][K];
  }
}

// fix_modify ID reset_average: start a new averaging interval (what the coupler does in code).
int FixFluidForce::modify_param(int narg, char **arg)
{
  if (narg >= 1 && strcmp(arg[0], "reset_average") == 0) {
    reset_average();
    return 1;
  }
  return 0;
}

double FixFluidForce::compute_vector(int n)
{
  if (n == 3) {
    const double mine[2] = {nrefresh, nlift};
    double all[2];
    MPI_Allreduce(mine, all, 2, MPI_DOUBLE, MPI_SUM, world);
    return all[1] > 0.0 ? all[0] / all[1] : 0.0;
  }
  double all = 0.0;
  MPI_Allreduce(&total[n], &all, 1, MPI_DOUBLE, MPI_SUM, world);
  return all;
}

double FixFluidForce::memory_usage()
{
  return (double) atom->nmax * ((NCOLS + NSUM) * sizeof(double) + sizeof(fluid::Kept));
}

void FixFluidForce::grow_arrays(int nmax)
{
  memory->grow(array_atom, nmax, NCOLS, "fluid/force:array_atom");
  memory->grow(fsum, nmax, NSUM, "fluid/force:fsum");
  memory->grow(kept, nmax, "fluid/force:kept");
}

void FixFluidForce::copy_arrays(int i, int j, int)
{
  for (int m = 0; m < NCOLS; m++) array_atom[j][m] = array_atom[i][m];
  for (int m = 0; m < NSUM; m++) fsum[j][m] = fsum[i][m];
  kept[j] = kept[i];
}

void FixFluidForce::set_arrays(int i)
{
  for (int m = 0; m < NCOLS; m++) array_atom[i][m] = 0.0;
  for (int m = 0; m < NSUM; m++) fsum[i][m] = 0.0;
  kept[i] = fluid::Kept();
}

// The kept coefficients travel with their atom (exchange, restart), so that a run gives the same
// forces whatever the decomposition and across a restart.
void FixFluidForce::pack_cache(int i, double *buf) const
{
  static_assert(sizeof(lift::Coefficients) == NCACHE * sizeof(double),
                "pack_cache/unpack_cache list every member of lift::Coefficients");
  const lift::Coefficients &c = kept[i].lift;
  const double v[NCACHE] = {c.d,   c.w2_lo,     c.w2_hi, c.om2_lo,   c.om2_hi,   c.Om2_lo,
                            c.Om2_hi, c.low, c.near_jump, c.shear, c.rotation, c.torque};
  for (int m = 0; m < NCACHE; m++) buf[m] = v[m];
}

void FixFluidForce::unpack_cache(int i, const double *buf)
{
  lift::Coefficients &c = kept[i].lift;
  double *v[NCACHE] = {&c.d,      &c.w2_lo, &c.w2_hi,      &c.om2_lo, &c.om2_hi,   &c.Om2_lo,
                       &c.Om2_hi, &c.low,   &c.near_jump, &c.shear,  &c.rotation, &c.torque};
  for (int m = 0; m < NCACHE; m++) *v[m] = buf[m];
}

// The running sum travels with its atom, so the interval average survives a move to another rank.
int FixFluidForce::pack_exchange(int i, double *buf)
{
  for (int m = 0; m < NCOLS; m++) buf[m] = array_atom[i][m];
  for (int m = 0; m < NSUM; m++) buf[NCOLS + m] = fsum[i][m];
  pack_cache(i, buf + NCOLS + NSUM);
  return NCOLS + NSUM + NCACHE;
}

int FixFluidForce::unpack_exchange(int nlocal, double *buf)
{
  for (int m = 0; m < NCOLS; m++) array_atom[nlocal][m] = buf[m];
  for (int m = 0; m < NSUM; m++) fsum[nlocal][m] = buf[NCOLS + m];
  kept[nlocal].bso = fluid::Kept::unset_bso();   // recomputed on first use
  unpack_cache(nlocal, buf + NCOLS + NSUM);
  return NCOLS + NSUM + NCACHE;
}

// Restart: the interval's step count (global) and, per atom, the last force, torque and drag
// coefficient and the interval sums, so that a run split by write_restart/read_restart hands the
// particles and the fluid the same impulses as the unsplit run.
// The global record: a marker, the step count (as -(count + 1) when no force was ever computed:
// then the file holds none to reuse), and what the kept coefficients were computed with (rho, mu,
// the terms, coeff_tol). A file without a marker (one value) is of the version before the
// coefficients were kept; one with RESTART_MARKER_V2 kept them without their window's bounds.
static constexpr double RESTART_MARKER = 7.1e300;
static constexpr double RESTART_MARKER_V2 = 7.0e300;

double FixFluidForce::terms_code() const
{
  return (lift_shear ? 1.0 : 0.0) + (lift_rotation ? 2.0 : 0.0) + (fluid_torque ? 4.0 : 0.0) +
         (integration == drag::Integration::exponential ? 8.0 : 0.0);
}

void FixFluidForce::write_restart(FILE *fp)
{
  if (comm->me != 0) return;
  const double v[6] = {RESTART_MARKER, computed ? double(nsum) : -double(nsum + 1), rho_f, mu, terms_code(), coeff_tol};
  const int n = sizeof(v);   // in bytes
  fwrite(&n, sizeof(int), 1, fp);
  fwrite(v, sizeof(double), 6, fp);
}

// Called before the per-atom records are read (unpack_restart): the kept coefficients are used only
// if this fix computes them as the one that wrote the file did.
void FixFluidForce::restart(char *buf)
{
  const double *b = reinterpret_cast<double *>(buf);
  const bool marked = b[0] == RESTART_MARKER || b[0] == RESTART_MARKER_V2;
  const double v = marked ? b[1] : b[0];
  restored = v >= 0.0;
  computed = restored;
  nsum = static_cast<int>(restored ? v : -v - 1.0);
  keep_restored_coefficients =
      b[0] == RESTART_MARKER && b[2] == rho_f && b[3] == mu && b[4] == terms_code() && b[5] == coeff_tol;
  if (marked && !keep_restored_coefficients && comm->me == 0)
    error->warning(FLERR, "fix fluid/force: {}: the lift and torque coefficients are recomputed",
                   b[0] == RESTART_MARKER ? "rho, mu, the lift and torque terms, coeff_tol or drag_integration differ from "
                                            "the restart file's (its stored force starts the run)"
                                          : "the restart file keeps them in an older layout");
}

int FixFluidForce::pack_restart(int i, double *buf)
{
  buf[0] = NRESTART + 1;   // the count of this fix's values (+1), the convention other fixes rely on
  double *b = buf + 1;
  for (int c = 0; c < 3; c++) {
    b[c] = array_atom[i][FX + c];
    b[3 + c] = array_atom[i][TQ + c];
  }
  b[6] = array_atom[i][K];
  for (int m = 0; m < NSUM; m++) b[7 + m] = fsum[i][m];
  pack_cache(i, b + 7 + NSUM);
  return NRESTART + 1;
}

void FixFluidForce::unpack_restart(int nlocal, int nth)
{
  double **extra = atom->extra;
  int m = 0;
  for (int i = 0; i < nth; i++) m += static_cast<int>(extra[nlocal][m]);
  const double *b = &extra[nlocal][m + 1];
  for (int c = 0; c < 3; c++) {
    array_atom[nlocal][FX + c] = b[c];
    array_atom[nlocal][TQ + c] = b[3 + c];
  }
  array_atom[nlocal][K] = b[6];
  for (int k = 0; k < NSUM; k++) fsum[nlocal][k] = b[7 + k];
  // A file of the version before the coefficients were kept holds none; those of another fix's
  // settings are not used: either way they are computed at the first step.
  const int nvalues = static_cast<int>(extra[nlocal][m]) - 1;
  if (nvalues != NRESTART && nvalues != NRESTART_V2 && nvalues != NRESTART_OLD)
    error->one(FLERR, "fix fluid/force: the restart file holds {} values per atom for this fix, expected {} "
               "(this version), {} or {} (earlier ones)", nvalues, (int) NRESTART, (int) NRESTART_V2, (int) NRESTART_OLD);
  if (nvalues == NRESTART && keep_restored_coefficients) unpack_cache(nlocal, b + 7 + NSUM);
  else kept[nlocal].lift = lift::Coefficients();
}

int FixFluidForce::size_restart(int) { return NRESTART + 1; }

int FixFluidForce::maxsize_restart() { return NRESTART + 1; }
