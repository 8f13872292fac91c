/* -------------------------------------------------------------------------
   jkrflow: fix cfd/couple (see fix_cfd_couple.h and doc/fix_cfd_couple.rst).

   fix ID group cfd/couple every N solver CMD [args n a1 .. an] [nprocs P] [case DIR] force FLUID-FIX-ID
                                [two_way yes|no] [scheme sequential|lagged] [timeout T] [margin M]
                                [environment FILE] [arg_template "WORDS"]
   (solver "CMD A1 A2" in quotes works too; LAMMPS substitutes no variables inside quotes)
------------------------------------------------------------------------- */
#include "fix_cfd_couple.h"

#include "atom_checks.h"
#include "errors.h"
#include "fix_fluid_force.h"

#include "jkrflow/coupler/intercomm.h"
#include "jkrflow/coupler/session.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "group.h"
#include "memory.h"
#include "modify.h"
#include "output.h"
#include "update.h"

#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <set>
#include <sstream>

using namespace LAMMPS_NS;
using namespace FixConst;
namespace cpl = jkrflow::coupler;

namespace {

// Live couplers: an MPI_COMM_SELF attribute's delete callback (run first thing in MPI_Finalize)
// stops them when LAMMPS ends on an error before the fix's destructor: the solver then ends too
// instead of waiting for the next command.
std::set<FixCfdCouple *> live;
int on_finalize(MPI_Comm, int, void *fix, void *)
{
  auto *f = static_cast<FixCfdCouple *>(fix);
  if (live.count(f)) f->shutdown();
  return MPI_SUCCESS;
}

// The arguments lesDemFoam takes when spawned (the default of arg_template): -case DIR when there
// is a case folder, -parallel on more than one CFD rank, and -coupled, its switch into the loop.
const char *const lesdemfoam_args = "[-case {case}] {parallel} -coupled";

// The words of an arg_template for this case folder and CFD rank count: {case} (the folder),
// {parallel} (-parallel on more than one rank) and {nprocs} in any word; a word with a placeholder
// that has no value here ({case} without a case folder, {parallel} on one rank) is left out, and
// so is a whole [ ... ] group with one. Returns false with `error` set for a malformed template.
bool expand_arg_template(const std::string &tmpl, const std::string &case_dir, int nprocs,
                         std::vector<std::string> &out, std::string &error)
{
  out.clear();
  std::istringstream words(tmpl);
  std::vector<std::string> group;
  bool in_group = false, group_valid = true;
  for (std::string w; words >> w;) {
    const bool opens = w.front() == '[', closes = w.back() == ']';
    if (opens) w.erase(0, 1);
    if (closes && !w.empty()) w.pop_back();
    if (opens && in_group) {
      error = "a [ inside a [ ... ] group";
      return false;
    }
    if (closes && !in_group && !opens) {
      error = "a ] without its [";
      return false;
    }
    if (opens) {
      in_group = true;
      group_valid = true;
      group.clear();
    }
    std::string word;
    bool valid = true;
    for (std::size_t i = 0; i < w.size(); i++) {
      if (w[i] == '}') {
        error = "a } without its { in '" + w + "'";
        return false;
      }
      if (w[i] != '{') {
        word += w[i];
        continue;
      }
      const std::size_t end = w.find_first_of("{}", i + 1);
      if (end == std::string::npos || w[end] != '}') {
        error = "a { without its } in '" + w + "'";
        return false;
      }
      const std::string name = w.substr(i + 1, end - i - 1);
      if (name == "case") {
        valid = valid && !case_dir.empty();
        word += case_dir;
      } else if (name == "parallel") {
        valid = valid && nprocs > 1;
        word += "-parallel";
      } else if (name == "nprocs") {
        word += std::to_string(nprocs);
      } else {
        error = "unknown placeholder {" + name + "} (expected {case}, {parallel} or {nprocs})";
        return false;
      }
      i = end;
    }
    if (in_group) {
      group_valid = group_valid && valid;
      if (!word.empty()) group.push_back(word);
      if (closes) {
        in_group = false;
        if (group_valid) out.insert(out.end(), group.begin(), group.end());
      }
    } else if (valid && !word.empty()) {
      out.push_back(word);
    }
  }
  if (in_group) {
    error = "a [ without its ]";
    return false;
  }
  return true;
}
}  // namespace

FixCfdCouple::FixCfdCouple(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), ncfd(1), fluid(nullptr), two_way(true), lagged(false), vorticity_sent(true), timeout(300.0), margin(-1.0), inter(MPI_COMM_NULL),
    any_unsampled(false), last_exchange(-1), written_step(-1), written_time(0.0), restored(false), keyval(MPI_KEYVAL_INVALID), dt_started(0.0),
    t_exchange(0.0), nexchange(0), base_exchanges(0), base_exchange(0.0), base_wait(0.0), base_pack(0.0)
{
  for (double &v : restored_state) v = -1.0;
  nevery = 0;
  int iarg = 3;
  while (iarg < narg) {
    const std::string key = arg[iarg];
    if (iarg + 1 >= narg) error->all(FLERR, "fix cfd/couple: keyword '{}' needs a value", key);
    const char *v = arg[iarg + 1];
    if (key == "every") {
      nevery = utils::inumeric(FLERR, v, false, lmp);
      if (nevery < 1) error->all(FLERR, "fix cfd/couple: every = {} must be >= 1 (DEM steps per CFD step)", nevery);
    } else if (key == "solver") {
      command = v;
    } else if (key == "args") {
      const int n = utils::inumeric(FLERR, v, false, lmp);
      if (n < 0 || iarg + 1 + n >= narg)
        error->all(FLERR, "fix cfd/couple: args {} needs {} words after it", n, n);
      for (int k = 0; k < n; k++) extra_args.push_back(arg[iarg + 2 + k]);
      iarg += n;
    } else if (key == "nprocs") {
      ncfd = utils::inumeric(FLERR, v, false, lmp);
      if (ncfd < 1) error->all(FLERR, "fix cfd/couple: nprocs = {} must be >= 1", ncfd);
    } else if (key == "case") {
      case_dir = v;
    } else if (key == "force") {
      force_id = v;
    } else if (key == "two_way") {
      const std::string s = v;
      if (s != "yes" && s != "no") error->all(FLERR, "fix cfd/couple: two_way must be yes or no, not '{}'", s);
      two_way = s == "yes";
    } else if (key == "scheme") {
      const std::string s = v;
      if (s != "sequential" && s != "lagged")
        error->all(FLERR, "fix cfd/couple: scheme must be sequential or lagged, not '{}'", s);
      lagged = s == "lagged";
    } else if (key == "timeout") {
      timeout = utils::numeric(FLERR, v, false, lmp);
      if (!(timeout > 0.0)) error->all(FLERR, "fix cfd/couple: timeout = {} must be > 0 (seconds)", timeout);
    } else if (key == "environment") {
      // Made absolute now: bash would look a bare name up on PATH, and 'shell cd' moves relative ones.
      // Checked on rank 0 only (other hosts may not see the file; the solver starts from rank 0).
      char *full = realpath(v, nullptr);
      const bool found = full != nullptr;
      environment = found ? full : v;
      std::free(full);
      if (comm->me == 0 && (!found || access(environment.c_str(), R_OK) != 0))
        jkrflow::error_one(lmp, FLERR, "fix cfd/couple: environment file '{}' cannot be read (the bash file the solver's "
                          "launcher sources first, e.g. /usr/share/openfoam/etc/bashrc)", v);
    } else if (key == "arg_template") {
      if (std::string(v).find_first_not_of(" \t") == std::string::npos)
        error->all(FLERR, "fix cfd/couple: arg_template is empty (arg_template none appends no arguments)");
      arg_template_given = true;
      arg_template = std::strcmp(v, "none") == 0 ? std::string() : std::string(v);
    } else if (key == "margin") {
      margin = utils::numeric(FLERR, v, false, lmp);
      if (!(margin >= 0.0)) error->all(FLERR, "fix cfd/couple: margin = {} must be >= 0", margin);
    } else {
      error->all(FLERR, "fix cfd/couple: unknown keyword '{}' (expected every, solver, args, nprocs, case, force, "
                        "two_way, scheme, timeout, margin, environment or arg_template)", key);
    }
    iarg += 2;
  }
  if (nevery == 0) error->all(FLERR, "fix cfd/couple: missing 'every N' (DEM steps per CFD step)");
  if (command.empty()) error->all(FLERR, "fix cfd/couple: missing 'solver \"CMD [ARGS]\"'");
  if (force_id.empty()) error->all(FLERR, "fix cfd/couple: missing 'force ID' (the fix fluid/force whose forces go to the fluid)");
  if (!arg_template_given) arg_template = lesdemfoam_args;
  {
    std::vector<std::string> words;
    std::string why;
    if (!expand_arg_template(arg_template, case_dir, ncfd, words, why))
      error->all(FLERR, "fix cfd/couple: arg_template '{}': {}", arg_template, why);
  }
  if (!(atom->radius_flag && atom->omega_flag)) error->all(FLERR, "fix cfd/couple requires atom_style sphere (radius and omega)");

  peratom_flag = 1;
  size_peratom_cols = cpl::sample_columns;
  peratom_freq = 1;
  vector_flag = 1;
  size_vector = 4;
  extvector = 0;
  create_attribute = 1;   // atoms created between exchanges: no fluid force until sampled
  maxexchange = cpl::sample_columns + 1;   // per-atom values in pack_exchange
  restart_global = 1;     // the coupled state a restart file belongs to
  FixCfdCouple::grow_arrays(atom->nmax);
  atom->add_callback(Atom::GROW);
  for (int i = 0; i < atom->nlocal; i++) set_arrays(i);
  any_unsampled = false;   // those exist before the first exchange, which samples them all
  std::fill(unsampled.begin(), unsampled.end(), 0);
}

FixCfdCouple::~FixCfdCouple()
{
  shutdown();
  atom->delete_callback(id, Atom::GROW);
  memory->destroy(array_atom);
}

int FixCfdCouple::setmask() { return PRE_FORCE | END_OF_STEP; }

void FixCfdCouple::init()
{
  jkrflow::warn_if_empty(lmp, "fix cfd/couple", igroup, warned_empty);
  const int i = modify->find_fix(force_id);
  if (i < 0) error->all(FLERR, "fix cfd/couple: no fix with ID '{}' (force keyword)", force_id);
  fluid = dynamic_cast<FixFluidForce *>(modify->fix[i]);
  if (!fluid) error->all(FLERR, "fix cfd/couple: fix '{}' is a {}, not a fluid/force (force keyword)", force_id,
                         modify->fix[i]->style);
  if (domain->triclinic) error->all(FLERR, "fix cfd/couple does not support triclinic boxes");
  check_restart_intervals();
}

// Restart files must be written where the fluid's state is the particles' (a multiple of N):
// a restart interval that is not a multiple is an error now rather than at the restart.
void FixCfdCouple::check_restart_intervals()
{
  const int every[2] = {output->restart_flag_single ? output->restart_every_single : 0,
                        output->restart_flag_double ? output->restart_every_double : 0};
  for (int e : every)
    if (e > 0 && e % nevery != 0)
      error->all(FLERR, "fix cfd/couple: restart files every {} steps, which is not a multiple of every {}: the "
                 "fluid's state matches the particles only at exchanges (use a multiple of {})", e, nevery, nevery);
}

void FixCfdCouple::coupling_error(const char *what)
{
  cpl::forget_launch_reports();
  jkrflow::error_one(lmp, FLERR, "fix cfd/couple: {}", what);
  std::abort();   // not reached: error_one does not return
}

void FixCfdCouple::start()
{
  std::istringstream words(command);
  cpl::SpawnRequest req;
  words >> req.command;
  for (std::string w; words >> w;) req.args.push_back(w);
  req.args.insert(req.args.end(), extra_args.begin(), extra_args.end());
  // Then the solver's own form of the case folder, the parallel run and the coupled mode
  // (arg_template, checked when the fix was defined)
  std::vector<std::string> appended;
  std::string why;
  expand_arg_template(arg_template, case_dir, ncfd, appended, why);
  req.args.insert(req.args.end(), appended.begin(), appended.end());
  req.nprocs = ncfd;
  req.start_timeout_s = timeout;
  // Through jkrflow-launch: a solver that dies before it joins ends the run at once with its exit
  // status and last lines, and the launcher sources the solver's environment file.
  // Only rank 0 starts the solver: it alone looks for the launcher.
  if (comm->me == 0) {
    try {
      req.launcher = cpl::default_launcher();
    } catch (const cpl::CouplingError &e) {
      jkrflow::error_one(lmp, FLERR, "fix cfd/couple: {}", e.what());
    }
    if (req.launcher.empty() && !environment.empty())
      jkrflow::error_one(lmp, FLERR, "fix cfd/couple: 'environment {}' needs jkrflow-launch, which was not found (it is built "
                 "with the plugin into build/bin; or set JKRFLOW_LAUNCH)", environment);
    if (req.launcher.empty())
      error->warning(FLERR, "fix cfd/couple: jkrflow-launch not found (set JKRFLOW_LAUNCH): a solver that dies "
                     "before it joins is noticed only after the timeout of {} s", timeout);
  }
  req.source = environment;

  cpl::Setup s;
  s.step = update->ntimestep;
  s.time = update->atime + (update->ntimestep - update->atimestep) * update->dt;
  if (restored) {
    // This run continues a coupled one from its restart file: the CFD side starts from the fields
    // it wrote with that restart (lesDemFoam checks their DEM step), or this is an error.
    const bigint n = bigint(restored_state[0]), wstep = bigint(restored_state[1]), fstep = bigint(restored_state[2]);
    const double cfd_time = restored_state[3];
    if (n != nevery)
      error->all(FLERR, "fix cfd/couple: the restart file was written with every {}, this fix has every {}: keep N "
                 "when continuing a coupled run", n, nevery);
    if (restored_state[4] != update->dt)
      error->all(FLERR, "fix cfd/couple: the restart file was written with timestep {:.6g}, this run has {:.6g}: keep "
                 "the time step when continuing a coupled run", restored_state[4], update->dt);
    if (cfd_time < 0.0)
      error->all(FLERR, "fix cfd/couple: the restart file was written at step {}, which is not a multiple of every {}: "
                 "the fluid's state is that of step {} (its last exchange), so the coupled run cannot continue from it "
                 "(write restarts at multiples of {})", wstep, nevery, fstep, nevery);
    if (wstep != update->ntimestep)
      error->all(FLERR, "fix cfd/couple: the coupled state of the restart file is that of step {}, but the run is at "
                 "step {} (reset_timestep after read_restart?)", wstep, update->ntimestep);
    s.restarted = 1;
    s.cfd_time = cfd_time;
  }
  if (update->ntimestep % nevery != 0)
    error->all(FLERR, "fix cfd/couple: the coupled run starts at step {}, which is not a multiple of every {}: the "
               "fluid steps N DEM steps at a time from an exchange (use reset_timestep to a multiple of {} before "
               "the first coupled run)", update->ntimestep, nevery, nevery);
  s.dt_dem = update->dt;
  s.steps_per_exchange = nevery;
  s.two_way = two_way ? 1 : 0;
  s.lagged = lagged ? 1 : 0;
  // A scene without lift or torque pays no curl(u) sampling. Fixed for the solver's session: a
  // later run whose fixes read the vorticity is an error (setup_pre_force).
  vorticity_sent = vorticity_needed();
  s.vorticity = vorticity_sent ? 1 : 0;
  for (int d = 0; d < 3; d++) {
    s.lo[d] = domain->boxlo[d];
    s.hi[d] = domain->boxhi[d];
    s.periodic[d] = domain->periodicity[d];
  }
  s.rho_f = fluid->fluid_density();
  s.mu_f = fluid->fluid_viscosity();
  double rmax = 0.0, all = 0.0;
  for (int i = 0; i < atom->nlocal; i++) rmax = std::max(rmax, atom->radius[i]);
  MPI_Allreduce(&rmax, &all, 1, MPI_DOUBLE, MPI_MAX, world);
  s.margin = margin >= 0.0 ? margin : 2.0 * all;

  try {
    inter = cpl::spawn_peer(req, world);
    cpl::handshake(inter, world, cpl::Role::dem, timeout);
    session = std::make_unique<cpl::DemSession>(inter, world, timeout);
    const cpl::Domain &dom = session->setup(s);
    if (comm->me == 0)
      utils::logmesg(lmp, "fix cfd/couple: solver '{}' on {} rank(s), CFD step {:.6g} s = {} DEM steps, {}, {}\n",
                     req.command, int(dom.boxes.size()), nevery * update->dt, nevery,
                     two_way ? "two-way" : "one-way (the fluid ignores the particles)",
                     lagged ? "lagged (each interval sees the field one CFD step old)" : "sequential");
  } catch (const cpl::CouplingError &e) {
    coupling_error(e.what());
  }
  live.insert(this);
  MPI_Comm_create_keyval(MPI_COMM_NULL_COPY_FN, on_finalize, &keyval, nullptr);
  MPI_Comm_set_attr(MPI_COMM_SELF, keyval, this);
}

void FixCfdCouple::shutdown()
{
  if (!live.count(this)) return;
  live.erase(this);
  try {
    // stop() waits (up to the timeout) until the solver has written its last fields
    if (session) session->stop(update->ntimestep);
    cpl::disconnect(inter, 30.0);
  } catch (const cpl::CouplingError &e) {
    if (comm->me == 0) fprintf(stderr, "fix cfd/couple: while stopping the solver: %s\n", e.what());
  }
  session.reset();
  if (keyval != MPI_KEYVAL_INVALID) {
    int finalized = 0;
    MPI_Finalized(&finalized);
    if (!finalized) {
      // Not from the callback itself (deleting the attribute there would recurse).
      int flag = 0;
      void *val = nullptr;
      MPI_Comm_get_attr(MPI_COMM_SELF, keyval, &val, &flag);
      if (flag) {
        MPI_Comm_set_attr(MPI_COMM_SELF, keyval, nullptr);
        MPI_Comm_free_keyval(&keyval);
      }
    }
  }
}

// Whether any fix fluid/force that takes its sample from this fix reads the fluid vorticity.
bool FixCfdCouple::vorticity_needed() const
{
  for (int i = 0; i < modify->nfix; i++) {
    if (strcmp(modify->fix[i]->style, "fluid/force") != 0) continue;
    const auto *f = static_cast<const FixFluidForce *>(modify->fix[i]);
    const char *src = f->source_fix();
    if (f->uses_vorticity() && src && strcmp(src, id) == 0) return true;
  }
  return false;
}

void FixCfdCouple::setup_pre_force(int)
{
  if (session && !vorticity_sent && vorticity_needed())
    error->all(FLERR, "fix cfd/couple: the solver was started without sampling the fluid vorticity (no fix "
               "fluid/force reading this fix had lift or torque then), and one now does: the choice is made when "
               "the solver starts; keep the lift and torque terms across the runs of one coupled session");
  // Atoms that feel the fluid get their sample from this fix: every one must be in its group.
  int outside = 0, all = 0;
  tagint first = 0;
  for (int i = 0; i < atom->nlocal; i++)
    if ((atom->mask[i] & fluid->groupbit) && !(atom->mask[i] & groupbit)) {
      if (!outside) first = atom->tag[i];
      outside++;
    }
  MPI_Allreduce(&outside, &all, 1, MPI_INT, MPI_SUM, world);
  if (all > 0) {
    tagint id = 0;
    MPI_Allreduce(&first, &id, 1, MPI_LMP_TAGINT, MPI_MAX, world);
    error->all(FLERR, "fix cfd/couple: {} atoms of fix {}'s group {} (atom {}, ...) are not in this fix's group {}: "
               "they would feel no fluid (give both fixes the same group)", all, fluid->id,
               group->names[fluid->igroup], id, group->names[igroup]);
  }
  if (session && last_exchange >= 0 && (update->ntimestep < last_exchange || update->ntimestep >= last_exchange + nevery))
    error->all(FLERR, "fix cfd/couple: the step jumped from {} (the last exchange) to {} while coupled "
               "(reset_timestep?): the fluid's steps follow the DEM steps", last_exchange, update->ntimestep);
  if (!session) {
    start();
    dt_started = update->dt;
  } else if (update->dt != dt_started) {
    error->all(FLERR, "fix cfd/couple: the time step changed from {:.6g} to {:.6g} after the solver started (its "
               "step is fixed at every x dt = {:.6g}): keep the time step while coupled", dt_started, update->dt,
               nevery * dt_started);
  }
  exchange(false);   // the fluid at the particles now, without a fluid step
  // The vector reports the run's exchanges (from here on), not the set-up ones.
  base_exchanges = nexchange;
  base_exchange = t_exchange;
  base_wait = session->timings().wait;
  base_pack = session->timings().pack + session->timings().unpack;
}

// Atoms created since the last exchange have no sample yet: until they get one they see the fluid
// moving with them (u_f = v, omega_f = 2 omega, alpha_f = 1), i.e. no fluid force or torque.
void FixCfdCouple::pre_force(int)
{
  if (!any_unsampled) return;
  for (int i = 0; i < atom->nlocal; i++) {
    if (!unsampled[i]) continue;
    for (int c = 0; c < 3; c++) {
      array_atom[i][cpl::col_u + c] = atom->v[i][c];
      array_atom[i][cpl::col_omega + c] = 2.0 * atom->omega[i][c];
    }
    array_atom[i][cpl::col_alpha] = 1.0;
  }
}

// A restart file LAMMPS writes at this step (restart N) gets the solver's fields first, before
// the file is opened: a solver that fails while it writes then leaves the last restart file
// whole, not one cut short in its middle.
void FixCfdCouple::end_of_step()
{
  exchange(true);
  fluid->reset_average();
  if (session && output->restart_flag && output->next_restart == update->ntimestep) {
    try {
      written_time = session->write(update->ntimestep).time;
      written_step = update->ntimestep;
    } catch (const cpl::CouplingError &e) {
      coupling_error(e.what());
    }
  }
}

// The coupled state goes with each restart file: at a multiple of N the CFD side writes its fields
// now (with this DEM step) and this waits until they are on disk; elsewhere the fluid's state is
// not the particles' and a run from this file is refused (restart()).
void FixCfdCouple::write_restart(FILE *fp)
{
  double state[5] = {double(nevery), double(update->ntimestep), double(last_exchange), -1.0, update->dt};
  if (session && last_exchange == update->ntimestep && update->ntimestep % nevery == 0) {
    try {
      // Written at end_of_step for LAMMPS's restart output; now for write_restart.
      state[3] = written_step == update->ntimestep ? written_time : session->write(update->ntimestep).time;
      if (comm->me == 0)
        utils::logmesg(lmp, "fix cfd/couple: the solver wrote its fields at time {:.10g} with step {}\n", state[3],
                       update->ntimestep);
    } catch (const cpl::CouplingError &e) {
      coupling_error(e.what());
    }
  } else if (session && comm->me == 0) {
    error->warning(FLERR, "fix cfd/couple: restart file at step {}, not an exchange (every {}; the last was at step "
                   "{}): a coupled run cannot continue from it", update->ntimestep, nevery, last_exchange);
  }
  if (comm->me == 0) {
    const int n = 5 * sizeof(double);
    fwrite(&n, sizeof(int), 1, fp);
    fwrite(state, sizeof(double), 5, fp);
  }
}

void FixCfdCouple::restart(char *buf)
{
  const double *state = reinterpret_cast<double *>(buf);
  for (int k = 0; k < 5; k++) restored_state[k] = state[k];
  // A restart written before the solver ever started holds no coupled state: a fresh start.
  restored = state[2] >= 0.0 || state[3] >= 0.0;
}

void FixCfdCouple::exchange(bool advance)
{
  const double t0 = MPI_Wtime();
  const int nlocal = atom->nlocal;
  const int *mask = atom->mask;
  double **x = atom->x, **v = atom->v, **favg = fluid->array_atom;
  // The fluid advances N dt per step; an interval of other length (a run that did not start on a
  // multiple of N) hands over its impulse all the same: scale the average by its steps / N.
  const double scale = advance ? double(fluid->average_steps()) / nevery : 0.0;
  const int W = cpl::particle_width, S = cpl::sample_width;
  // The implicit source's coefficient is the drag law's k, the full rate at which a particle held
  // in place (deposited, in a wall-attached agglomerate) takes the fluid's momentum: stable for
  // any CFD step. A free particle that relaxes within the step (N dt >> tau_p) responds less,
  // k phi(N dt k/m), but using that would make the exchange with held particles unstable above
  // N dt k/m ~ 1.6 (a review); the cost is the implicit exchange's momentum lag there.
  std::vector<int> local;   // atoms of the group, in record order
  records.clear();
  for (int i = 0; i < nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    local.push_back(i);
    const double rec[W] = {double(atom->tag[i]), x[i][0], x[i][1], x[i][2], v[i][0], v[i][1], v[i][2],
                           atom->radius[i],
                           scale * favg[i][FixFluidForce::AVG], scale * favg[i][FixFluidForce::AVG + 1],
                           scale * favg[i][FixFluidForce::AVG + 2], scale * favg[i][FixFluidForce::KAVG]};
    records.insert(records.end(), rec, rec + W);
  }
  try {
    // The fluid's fields are written after the last step of a run (the next exchange would be
    // past its end) and after a step with a restart file, with the function objects of that step.
    const bool write_after = advance && (update->ntimestep + nevery > update->laststep ||
                                         (output->restart_flag && output->next_restart == update->ntimestep));
    session->exchange(advance ? cpl::Command::step : cpl::Command::sample, update->ntimestep, records.data(),
                      int(local.size()), samples, write_after);
  } catch (const cpl::CouplingError &e) {
    coupling_error(e.what());
  }
  for (std::size_t k = 0; k < local.size(); k++) {
    const int i = local[k];
    const double *s = &samples[k * S];
    if (s[cpl::s_found] == 0.0)
      jkrflow::error_one(lmp, FLERR, "fix cfd/couple: atom {} at ({:.6g}, {:.6g}, {:.6g}) is outside the CFD mesh "
                         "(no CFD rank holds it) at step {}", atom->tag[i], x[i][0], x[i][1], x[i][2],
                         update->ntimestep);
    for (int c = 0; c < 3; c++) {
      array_atom[i][cpl::col_u + c] = s[cpl::s_ux + c];
      array_atom[i][cpl::col_omega + c] = s[cpl::s_wx + c];
    }
    array_atom[i][cpl::col_alpha] = s[cpl::s_alpha];
    unsampled[i] = 0;
  }
  any_unsampled = false;
  for (int i = 0; i < nlocal; i++) any_unsampled = any_unsampled || unsampled[i];
  last_exchange = update->ntimestep;
  t_exchange += MPI_Wtime() - t0;
  nexchange++;
}

double FixCfdCouple::compute_vector(int n)
{
  if (n == 0) return double(nexchange - base_exchanges);
  if (n == 1) return t_exchange - base_exchange;
  const cpl::Timings none;
  const cpl::Timings &t = session ? session->timings() : none;
  if (n == 2) return t.wait - base_wait;
  return t.pack + t.unpack - base_pack;
}

double FixCfdCouple::memory_usage() { return double(atom->nmax) * (cpl::sample_columns * sizeof(double) + 1); }

void FixCfdCouple::grow_arrays(int nmax)
{
  memory->grow(array_atom, nmax, cpl::sample_columns, "cfd/couple:sample");
  unsampled.resize(nmax, 0);
}

void FixCfdCouple::copy_arrays(int i, int j, int)
{
  std::memcpy(array_atom[j], array_atom[i], sizeof(double) * cpl::sample_columns);
  unsampled[j] = unsampled[i];
}

void FixCfdCouple::set_arrays(int i)
{
  for (int m = 0; m < cpl::sample_columns; m++) array_atom[i][m] = 0.0;
  for (int c = 0; c < 3; c++) {
    array_atom[i][cpl::col_u + c] = atom->v[i][c];
    array_atom[i][cpl::col_omega + c] = 2.0 * atom->omega[i][c];
  }
  array_atom[i][cpl::col_alpha] = 1.0;
  unsampled[i] = 1;
  any_unsampled = true;
}

int FixCfdCouple::pack_exchange(int i, double *buf)
{
  for (int m = 0; m < cpl::sample_columns; m++) buf[m] = array_atom[i][m];
  buf[cpl::sample_columns] = unsampled[i];
  return cpl::sample_columns + 1;
}

int FixCfdCouple::unpack_exchange(int nlocal, double *buf)
{
  for (int m = 0; m < cpl::sample_columns; m++) array_atom[nlocal][m] = buf[m];
  unsampled[nlocal] = buf[cpl::sample_columns] != 0.0;
  any_unsampled = any_unsampled || unsampled[nlocal];
  return cpl::sample_columns + 1;
}
