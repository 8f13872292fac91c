/* -------------------------------------------------------------------------
   jkrflow: compute agglomerate (see compute_agglomerate.h and doc/compute_agglomerate.rst).

   Algorithm, per call (cached per time step):
   1. Local union-find over owned and ghost atoms: one union per live contact of the pair style,
      and one per ghost with the local copy of the same atom (periodic images on this rank).
   2. Labels (smallest atom ID of the set) are made global by alternating reverse (ghost -> owner,
      min) and forward (owner -> ghost) communication until no label changes: the number of
      rounds grows with the number of rank boundaries an agglomerate crosses, not its size.
   3. Each rank sends one record per (agglomerate, rank) it holds: ID, count, a member's
      position and the sum of the other members' minimum-image offsets from it, wall contact.
      All ranks merge the records (one allgather of agglomerates only, not of all particles)
      into sizes and periodic-aware centres of mass, and compute the statistics identically.
------------------------------------------------------------------------- */
#include "compute_agglomerate.h"

#include "atom_checks.h"
#include "contact_graph.h"
#include "errors.h"
#include "lammps_compat.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "fix.h"
#include "force.h"
#include "memory.h"
#include "modify.h"
#include "pair.h"
#include "update.h"

#include <algorithm>
#include <cstring>
#include <limits>

using namespace LAMMPS_NS;
namespace agg_stats = jkrflow::agglomerate;

namespace {
constexpr int RECORD = 9;   // label, count, member x (3), sum of offsets (3), touches a wall
const char *VECTOR_NAMES[] = {"n_agglomerates", "fraction_in_agglomerates", "mean_size",
                              "max_size", "fraction_deposited", "n_particles", "n_contacts",
                              "n_deposited_agglomerates"};
const char *ARRAY_NAMES[] = {"r_mid", "C_particles", "C_agglomerates", "particles", "agglomerates"};
}  // namespace

const char *ComputeAgglomerate::vector_name(int i) { return VECTOR_NAMES[i]; }
const char *ComputeAgglomerate::array_name(int j) { return ARRAY_NAMES[j]; }

ComputeAgglomerate::ComputeAgglomerate(LAMMPS *lmp, int narg, char **arg) :
    Compute(lmp, narg, arg), pair(nullptr), walls_auto(true), radial_on(false), by_volume(false),
    nhist(20), analysed(-1), comm_mode(COMM_LABEL), changed_by_comm(0), nmax(0), agg(nullptr)
{
  int iarg = 3;
  while (iarg < narg) {
    const std::string key = arg[iarg];
    auto need = [&](int n) {
      if (iarg + n >= narg) error->all(FLERR, "compute agglomerate: keyword '{}' needs {} value(s)", key, n);
    };
    if (key == "radial") {
      need(5);
      const std::string dim = arg[iarg + 1];
      if (dim != "x" && dim != "y" && dim != "z")
        error->all(FLERR, "compute agglomerate: radial axis must be x, y or z, not '{}'", dim);
      radial.axis = dim[0] - 'x';
      radial.c1 = utils::numeric(FLERR, arg[iarg + 2], false, lmp);
      radial.c2 = utils::numeric(FLERR, arg[iarg + 3], false, lmp);
      radial.R = utils::numeric(FLERR, arg[iarg + 4], false, lmp);
      radial.nbins = utils::inumeric(FLERR, arg[iarg + 5], false, lmp);
      if (!(radial.R > 0.0)) error->all(FLERR, "compute agglomerate: radial radius R = {} must be > 0", radial.R);
      if (radial.nbins < 1) error->all(FLERR, "compute agglomerate: radial sections = {} must be >= 1", radial.nbins);
      radial_on = true;
      iarg += 6;
    } else if (key == "norm") {
      need(1);
      const std::string v = arg[iarg + 1];
      if (v != "sections" && v != "volume")
        error->all(FLERR, "compute agglomerate: norm must be 'sections' or 'volume', not '{}'", v);
      by_volume = v == "volume";
      iarg += 2;
    } else if (key == "histogram") {
      need(1);
      nhist = utils::inumeric(FLERR, arg[iarg + 1], false, lmp);
      if (nhist < 2) error->all(FLERR, "compute agglomerate: histogram size = {} must be >= 2", nhist);
      iarg += 2;
    } else if (key == "wall") {
      need(1);
      const std::string v = arg[iarg + 1];
      if (v == "none") {
        wall_ids.clear();
        walls_auto = false;
      } else if (v == "auto") {
        wall_ids.clear();
        walls_auto = true;
      } else {
        if (walls_auto) wall_ids.clear();
        walls_auto = false;
        wall_ids.push_back(v);
      }
      iarg += 2;
    } else {
      error->all(FLERR, "compute agglomerate: unknown keyword '{}' (expected radial, norm, histogram or wall)", key);
    }
  }
  if (!atom->radius_flag) error->all(FLERR, "compute agglomerate requires atom_style sphere (atom radii)");
  if (domain->triclinic) error->all(FLERR, "compute agglomerate does not support triclinic boxes");

  vector_flag = 1;
  size_vector = N_SCALARS + nhist;
  extvector = 0;
  vector = new double[size_vector]();
  if (radial_on) {
    array_flag = 1;
    size_array_rows = radial.nbins;
    size_array_cols = N_COLS;
    extarray = 0;
    memory->create(array, radial.nbins, N_COLS, "agglomerate:array");
    for (int k = 0; k < radial.nbins; k++) std::fill(array[k], array[k] + N_COLS, 0.0);
  }
  peratom_flag = 1;
  size_peratom_cols = 3;
  comm_forward = 1;
  comm_reverse = 1;
}

ComputeAgglomerate::~ComputeAgglomerate()
{
  delete[] vector;
  if (radial_on) memory->destroy(array);
  memory->destroy(agg);
}

void ComputeAgglomerate::init()
{
  jkrflow::warn_if_empty(lmp, "compute agglomerate", igroup, warned_empty);
  int dim = 0;
  pair = force->pair ? static_cast<jkrflow::ContactGraph *>(force->pair->extract("jkrflow_contacts", dim)) : nullptr;
  if (!pair) error->all(FLERR, "compute agglomerate requires pair_style jkr/rolling (its contacts define the agglomerates)");
  if (atom->map_style == Atom::MAP_NONE)
    error->all(FLERR, "compute agglomerate requires an atom map (atom_modify map array or yes)");
  walls.clear();
  if (walls_auto) {
    for (int i = 0; i < modify->nfix; i++)
      if (auto *w = static_cast<jkrflow::WallTouches *>(modify->fix[i]->extract("jkrflow_wall_touches", dim)))
        walls.push_back(w);
  } else {
    for (const auto &id : wall_ids) {
      const int i = modify->find_fix(id);
      if (i < 0) error->all(FLERR, "compute agglomerate: no fix with ID '{}' (wall keyword)", id);
      auto *w = static_cast<jkrflow::WallTouches *>(modify->fix[i]->extract("jkrflow_wall_touches", dim));
      if (!w) error->all(FLERR, "compute agglomerate: fix '{}' is a {}, not a wall/jkr (wall keyword)", id, modify->fix[i]->style);
      walls.push_back(w);
    }
  }
  analysed = -1;
}

void ComputeAgglomerate::minimum_image(double *d) const
{
  for (int k = 0; k < 3; k++)
    if (domain->periodicity[k]) d[k] -= domain->prd[k] * std::round(d[k] / domain->prd[k]);
}

void ComputeAgglomerate::propagate_labels(int nall)
{
  const int *mask = atom->mask;
  for (;;) {
    cmin.assign(nall, std::numeric_limits<double>::infinity());
    for (int i = 0; i < nall; i++)
      if (mask[i] & groupbit) {
        const int r = sets.find(i);
        cmin[r] = std::min(cmin[r], label[i]);
      }
    int changed = 0;
    for (int i = 0; i < nall; i++)
      if (mask[i] & groupbit) {
        const double v = cmin[sets.find(i)];
        if (v < label[i]) {
          label[i] = v;
          changed = 1;
        }
      }
    comm_mode = COMM_LABEL;
    changed_by_comm = 0;
    jkrflow::reverse_comm(comm, this);
    jkrflow::forward_comm(comm, this);
    changed |= changed_by_comm;
    int any = 0;
    MPI_Allreduce(&changed, &any, 1, MPI_INT, MPI_MAX, world);
    if (!any) return;
  }
}

void ComputeAgglomerate::analyse()
{
  if (analysed == update->ntimestep) return;
  if (!pair || !pair->has_contacts())
    error->all(FLERR, "compute agglomerate: pair jkr/rolling has no contacts yet; invoke the compute "
                      "during or after a run (run 0 will do)");
  analysed = update->ntimestep;

  const int nlocal = atom->nlocal, nall = nlocal + atom->nghost;
  const int *mask = atom->mask;
  const tagint *tag = atom->tag;
  double **x = atom->x;
  const bool newton = force->newton_pair;

  // 1. local sets
  sets.reset(nall);
  label.resize(nall);
  degree.assign(nall, 0.0);
  for (int i = 0; i < nall; i++) label[i] = (mask[i] & groupbit) ? double(tag[i]) : 0.0;
  double ncontacts = 0.0;
  pair->for_each_contact([&](int i, int j) {
    if (!(mask[i] & groupbit) || !(mask[j] & groupbit)) return;
    sets.unite(i, j);
    degree[i] += 1.0;
    degree[j] += 1.0;
    ncontacts += (j < nlocal || newton) ? 1.0 : 0.5;   // newton off: a pair with a ghost is on both ranks
  });
  for (int g = nlocal; g < nall; g++)
    if (mask[g] & groupbit) {
      const int m = atom->map(tag[g]);
      if (m >= 0 && m != g) sets.unite(g, m);
    }
  comm_mode = COMM_DEGREE;
  jkrflow::reverse_comm(comm, this);   // contacts stored on another rank or on a periodic image

  // 2. global labels
  propagate_labels(nall);

  // 3. records of the agglomerates held here; singles and the particle profile directly
  const int nbins = radial_on ? radial.nbins : 0;
  std::vector<double> sums(3 + nbins, 0.0);   // particles, deposited singles, contacts, profile
  sums[2] = ncontacts;
  std::vector<double> mine;
  std::vector<int> slot(nlocal, -1);          // owned atom -> its record here
  {
    std::vector<std::pair<double, int>> order;   // (label, atom) of owned atoms in agglomerates
    for (int i = 0; i < nlocal; i++) {
      if (!(mask[i] & groupbit)) continue;
      sums[0] += 1.0;
      if (radial_on) sums[3 + radial.bin(x[i])] += 1.0;
      if (degree[i] > 0.0) {
        order.emplace_back(label[i], i);
      } else {
        for (auto *w : walls)
          if (w->touching(i)) {
            sums[1] += 1.0;
            break;
          }
      }
    }
    std::sort(order.begin(), order.end());
    for (std::size_t n = 0; n < order.size(); n++) {
      const int i = order[n].second;
      if (n == 0 || order[n].first != order[n - 1].first) {
        mine.insert(mine.end(), {order[n].first, 0.0, x[i][0], x[i][1], x[i][2], 0.0, 0.0, 0.0, 0.0});
      }
      double *rec = &mine[mine.size() - RECORD];
      rec[1] += 1.0;
      double d[3] = {x[i][0] - rec[2], x[i][1] - rec[3], x[i][2] - rec[4]};
      minimum_image(d);
      for (int c = 0; c < 3; c++) rec[5 + c] += d[c];
      if (rec[8] == 0.0)
        for (auto *w : walls)
          if (w->touching(i)) {
            rec[8] = 1.0;
            break;
          }
      slot[i] = int(mine.size() / RECORD) - 1;
    }
  }
  std::vector<double> total(sums.size());
  MPI_Allreduce(sums.data(), total.data(), int(sums.size()), MPI_DOUBLE, MPI_SUM, world);

  const int nprocs = comm->nprocs;
  int nmine = int(mine.size());
  std::vector<int> counts(nprocs), displs(nprocs, 0);
  MPI_Allgather(&nmine, 1, MPI_INT, counts.data(), 1, MPI_INT, world);
  for (int p = 1; p < nprocs; p++) displs[p] = displs[p - 1] + counts[p - 1];
  std::vector<double> all(displs[nprocs - 1] + counts[nprocs - 1]);
  MPI_Allgatherv(mine.data(), nmine, MPI_DOUBLE, all.data(), counts.data(), displs.data(), MPI_DOUBLE, world);

  // Merge the records of each agglomerate (stable sort keeps the rank order: same result everywhere).
  const int nrec = int(all.size() / RECORD);
  std::vector<int> idx(nrec);
  for (int r = 0; r < nrec; r++) idx[r] = r;
  std::stable_sort(idx.begin(), idx.end(), [&](int a, int b) { return all[a * RECORD] < all[b * RECORD]; });
  struct Agg { double label, count, com[3]; bool wall; };
  std::vector<Agg> aggs;
  double off[3] = {0.0, 0.0, 0.0};   // sum of the members' offsets from the reference member
  for (int n = 0; n < nrec; n++) {
    const double *rec = &all[idx[n] * RECORD];
    if (aggs.empty() || aggs.back().label != rec[0]) {
      aggs.push_back({rec[0], 0.0, {rec[2], rec[3], rec[4]}, false});   // com holds the reference first
      off[0] = off[1] = off[2] = 0.0;
    }
    Agg &a = aggs.back();
    double shift[3] = {rec[2] - a.com[0], rec[3] - a.com[1], rec[4] - a.com[2]};
    minimum_image(shift);
    for (int c = 0; c < 3; c++) off[c] += rec[5 + c] + rec[1] * shift[c];
    a.count += rec[1];
    a.wall = a.wall || rec[8] != 0.0;
    const bool last = n + 1 == nrec || all[idx[n + 1] * RECORD] != rec[0];
    if (last) {
      for (int c = 0; c < 3; c++) a.com[c] += off[c] / a.count;
      domain->remap(a.com);
    }
  }

  // Statistics (identical on every rank).
  const double N = total[0];
  std::vector<double> sizes;
  sizes.reserve(aggs.size());
  double deposited = total[1], ndep_agg = 0.0;
  std::vector<double> agg_counts(nbins, 0.0);
  for (const Agg &a : aggs) {
    sizes.push_back(a.count);
    if (a.wall) {
      deposited += a.count;
      ndep_agg += 1.0;
    }
    if (radial_on) agg_counts[radial.bin(a.com)] += 1.0;
  }
  const agg_stats::Summary s = agg_stats::summarise(sizes, N);
  vector[N_AGG] = s.n_agglomerates;
  vector[FRACTION] = s.fraction;
  vector[MEAN_SIZE] = s.mean_size;
  vector[MAX_SIZE] = s.max_size;
  vector[FRACTION_DEPOSITED] = N > 0 ? deposited / N : 0.0;
  vector[N_PARTICLES] = N;
  vector[N_CONTACTS] = total[2];
  vector[N_DEPOSITED_AGG] = ndep_agg;
  const std::vector<double> hist = agg_stats::size_histogram(sizes, N, nhist);
  std::copy(hist.begin(), hist.end(), vector + N_SCALARS);
  if (radial_on) {
    const std::vector<double> pcount(total.begin() + 3, total.end());
    const std::vector<double> cp = agg_stats::normalised_density(pcount, by_volume);
    const std::vector<double> ca = agg_stats::normalised_density(agg_counts, by_volume);
    for (int k = 0; k < nbins; k++) {
      array[k][R_MID] = (k + 0.5) / nbins;
      array[k][C_PARTICLES] = cp[k];
      array[k][C_AGGLOMERATES] = ca[k];
      array[k][N_IN_SECTION] = pcount[k];
      array[k][AGG_IN_SECTION] = agg_counts[k];
    }
  }

  // Per atom: agglomerate ID (own ID for a single), size, deposited.
  if (atom->nmax > nmax) {
    memory->destroy(agg);
    nmax = atom->nmax;
    memory->create(agg, nmax, 3, "agglomerate:peratom");
    array_atom = agg;
  }
  for (int i = 0; i < nlocal; i++) {
    agg[i][0] = agg[i][1] = agg[i][2] = 0.0;
    if (!(mask[i] & groupbit)) continue;
    if (slot[i] < 0) {
      agg[i][0] = double(tag[i]);
      agg[i][1] = 1.0;
      for (auto *w : walls)
        if (w->touching(i)) agg[i][2] = 1.0;
      continue;
    }
    const double l = label[i];
    auto it = std::lower_bound(aggs.begin(), aggs.end(), l, [](const Agg &a, double v) { return a.label < v; });
    agg[i][0] = l;
    agg[i][1] = it->count;
    agg[i][2] = it->wall ? 1.0 : 0.0;
  }
}

void ComputeAgglomerate::compute_vector()
{
  invoked_vector = update->ntimestep;
  analyse();
}

void ComputeAgglomerate::compute_array()
{
  invoked_array = update->ntimestep;
  analyse();
}

void ComputeAgglomerate::compute_peratom()
{
  invoked_peratom = update->ntimestep;
  analyse();
}

int ComputeAgglomerate::pack_forward_comm(int n, int *list, double *buf, int, int *)
{
  for (int k = 0; k < n; k++) buf[k] = label[list[k]];
  return n;
}

void ComputeAgglomerate::unpack_forward_comm(int n, int first, double *buf)
{
  for (int k = 0; k < n; k++) label[first + k] = buf[k];
}

int ComputeAgglomerate::pack_reverse_comm(int n, int first, double *buf)
{
  const std::vector<double> &v = comm_mode == COMM_LABEL ? label : degree;
  for (int k = 0; k < n; k++) buf[k] = v[first + k];
  return n;
}

void ComputeAgglomerate::unpack_reverse_comm(int n, int *list, double *buf)
{
  if (comm_mode == COMM_DEGREE) {
    for (int k = 0; k < n; k++) degree[list[k]] += buf[k];
    return;
  }
  for (int k = 0; k < n; k++)
    if (buf[k] < label[list[k]]) {
      label[list[k]] = buf[k];
      changed_by_comm = 1;
    }
}

double ComputeAgglomerate::memory_usage()
{
  return double(nmax) * 3 * sizeof(double) + double(label.capacity() + degree.capacity() + cmin.capacity()) * sizeof(double) +
         double(label.capacity()) * 2 * sizeof(int);
}
