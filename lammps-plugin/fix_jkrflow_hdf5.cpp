/* -------------------------------------------------------------------------
   jkrflow: fix jkrflow/hdf5 (see fix_jkrflow_hdf5.h and doc/fix_jkrflow_hdf5.rst).

   Every record is flushed when written, so a run that stops (error, kill, wall-time limit)
   leaves a file that opens with everything up to the last completed record.
------------------------------------------------------------------------- */
#include "fix_jkrflow_hdf5.h"

#include "compute_agglomerate.h"
#include "errors.h"
#include "h5_file.h"

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "group.h"
#include "modify.h"
#include "update.h"
#include "version.h"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <numeric>

using namespace LAMMPS_NS;
using namespace FixConst;

namespace {
std::string snapshot_path(bigint step)
{
  char buf[48];
  std::snprintf(buf, sizeof(buf), "/snapshots/%012lld", (long long) step);
  return buf;
}
}  // namespace

FixJkrflowHDF5::FixJkrflowHDF5(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), agg(nullptr), stats_every(0), snapshot_every(0), xdmf(true), append(false), time_offset(0.0), initialised(false),
    last_stats(-1), last_snapshot(-1)
{
  if (narg < 4) error->all(FLERR, "fix jkrflow/hdf5: expected a file name: fix ID group jkrflow/hdf5 FILE.h5 keyword values ...");
  filename = arg[3];
  int iarg = 4;
  while (iarg < narg) {
    const std::string key = arg[iarg];
    auto need = [&](int n) {
      if (iarg + n >= narg) error->all(FLERR, "fix jkrflow/hdf5: keyword '{}' needs {} value(s)", key, n);
    };
    if (key == "stats") {
      need(2);
      compute_id = arg[iarg + 1];
      stats_every = utils::inumeric(FLERR, arg[iarg + 2], false, lmp);
      if (stats_every <= 0) error->all(FLERR, "fix jkrflow/hdf5: stats interval = {} must be > 0", stats_every);
      iarg += 3;
    } else if (key == "snapshot") {
      need(1);
      snapshot_every = utils::inumeric(FLERR, arg[iarg + 1], false, lmp);
      if (snapshot_every <= 0) error->all(FLERR, "fix jkrflow/hdf5: snapshot interval = {} must be > 0", snapshot_every);
      iarg += 2;
    } else if (key == "attribute") {
      need(2);
      attributes.emplace_back(arg[iarg + 1], arg[iarg + 2]);
      iarg += 3;
    } else if (key == "xdmf") {
      need(1);
      const std::string v = arg[iarg + 1];
      if (v != "yes" && v != "no") error->all(FLERR, "fix jkrflow/hdf5: xdmf must be yes or no, not '{}'", v);
      xdmf = v == "yes";
      iarg += 2;
    } else if (key == "append") {
      need(1);
      const std::string v = arg[iarg + 1];
      if (v != "yes" && v != "no") error->all(FLERR, "fix jkrflow/hdf5: append must be yes or no, not '{}'", v);
      append = v == "yes";
      iarg += 2;
    } else {
      error->all(FLERR, "fix jkrflow/hdf5: unknown keyword '{}' (expected stats, snapshot, attribute, xdmf or append)", key);
    }
  }
  if (stats_every == 0 && snapshot_every == 0)
    error->all(FLERR, "fix jkrflow/hdf5: nothing to write: give 'stats COMPUTE-ID N' and/or 'snapshot K'");
  nevery = stats_every && snapshot_every ? std::gcd(stats_every, snapshot_every) : stats_every + snapshot_every;
  const std::size_t dot = filename.rfind('.');
  xdmfname = (dot == std::string::npos || filename.find('/', dot) != std::string::npos ? filename : filename.substr(0, dot)) + ".xdmf";
  // A run continued from a restart file (it starts past step 0) would truncate the file of the
  // run it continues: refused, so that no records are lost.
  if (!append && update->ntimestep > 0) {
    int there = 0;
    if (comm->me == 0) there = access(filename.c_str(), F_OK) == 0;
    MPI_Bcast(&there, 1, MPI_INT, 0, world);
    if (there)
      error->all(FLERR, "fix jkrflow/hdf5: {} exists and this run starts at step {} (a continued run?): "
                 "'append yes' continues its series, or name another file; the file is left as it is",
                 filename, update->ntimestep);
  }
  // An existing file to append to is opened at setup, when the run's first step is known;
  // any other is created now, so that a bad path is an error at this command.
  int there = 0;
  if (append && comm->me == 0) there = access(filename.c_str(), F_OK) == 0;
  MPI_Bcast(&there, 1, MPI_INT, 0, world);
  if (!there) guarded("opening the file", [&] { file = std::make_unique<jkrflow::h5::File>(filename, world); });
}

FixJkrflowHDF5::~FixJkrflowHDF5() = default;

int FixJkrflowHDF5::setmask() { return END_OF_STEP; }

template <class F> void FixJkrflowHDF5::guarded(const char *what, F &&f)
{
  try {
    f();
  } catch (std::exception &e) {
    jkrflow::error_one(lmp, FLERR, "fix jkrflow/hdf5: {}: {}", what, e.what());
  }
}

void FixJkrflowHDF5::init()
{
  agg = nullptr;
  if (!compute_id.empty()) {
    const int i = modify->find_compute(compute_id);
    if (i < 0) error->all(FLERR, "fix jkrflow/hdf5: no compute with ID '{}' (stats keyword)", compute_id);
    agg = dynamic_cast<ComputeAgglomerate *>(modify->compute[i]);
    if (!agg) error->all(FLERR, "fix jkrflow/hdf5: compute '{}' is a {}, not an agglomerate (stats keyword)",
                         compute_id, modify->compute[i]->style);
  }
}

double FixJkrflowHDF5::sim_time() const
{
  return update->atime + double(update->ntimestep - update->atimestep) * update->dt + time_offset;
}

void FixJkrflowHDF5::open_layout()
{
  auto &f = *file;
  f.attribute("/", "jkrflow_version", std::string(JKRFLOW_VERSION));
  f.attribute("/", "lammps_version", std::string(LAMMPS_VERSION));
  f.attribute("/", "units", std::string(update->unit_style));
  f.attribute("/", "timestep", update->dt);
  f.attribute("/", "nprocs", double(comm->nprocs));
  f.attribute("/", "group", std::string(group->names[igroup]));
  f.group("/parameters");
  for (const auto &a : attributes) {
    if (utils::is_double(a.second))
      f.attribute("/parameters", a.first, std::stod(a.second));
    else
      f.attribute("/parameters", a.first, a.second);
  }
  if (agg) {
    f.group("/stats");
    f.attribute("/stats", "compute", compute_id);
    f.attribute("/stats", "every", double(stats_every));
    f.series("/stats/step", 0, true);
    f.series("/stats/time", 0);
    for (int k = 0; k < ComputeAgglomerate::N_SCALARS; k++)
      f.series(std::string("/stats/") + ComputeAgglomerate::vector_name(k), 0);
    const int nh = agg->histogram_bins();
    f.series("/stats/size_histogram", nh);
    std::vector<double> sizes(nh);
    std::iota(sizes.begin(), sizes.end(), 1.0);
    f.attribute("/stats/size_histogram", "sizes", sizes);
    f.attribute("/stats/size_histogram", "last_bin", std::string("sizes >= the last value"));
    if (agg->has_radial()) {
      const auto &r = agg->radial_sections();
      f.group("/stats/radial");
      f.attribute("/stats/radial", "axis", std::string(1, char('x' + r.axis)));
      f.attribute("/stats/radial", "c1", r.c1);
      f.attribute("/stats/radial", "c2", r.c2);
      f.attribute("/stats/radial", "R", r.R);
      f.attribute("/stats/radial", "norm", std::string(agg->normalised_by_volume() ? "volume" : "sections"));
      std::vector<double> edges(r.nbins + 1);
      for (int k = 0; k <= r.nbins; k++) edges[k] = double(k) / r.nbins;
      f.attribute("/stats/radial", "r_edges", edges);
      for (int c = ComputeAgglomerate::C_PARTICLES; c < ComputeAgglomerate::N_COLS; c++)
        f.series(std::string("/stats/radial/") + ComputeAgglomerate::array_name(c), r.nbins);
    }
  }
  if (snapshot_every) {
    f.group("/snapshots");
    f.attribute("/snapshots", "every", double(snapshot_every));
  }
  f.flush();
}

// The series of an existing file continue at this run's first step: the records and snapshots
// of that step and later (a killed run may have gone past its last restart file) are dropped,
// the earlier ones kept. Everything is read and checked before anything is changed, so a file
// that does not fit (another case's parameters, another layout) is left as it is; `changing` is
// set once the file is being changed.
std::string FixJkrflowHDF5::continue_layout(jkrflow::h5::File &f, std::uint64_t &keep, bool &changing)
{
  const bigint start = update->ntimestep;
  changing = false;
  auto number_text = [](double v) {
    char buf[32];
    std::snprintf(buf, sizeof(buf), "%.17g", v);
    return std::string(buf);
  };
  for (const auto &a : attributes) {
    if (!f.has_attribute("/parameters", a.first)) continue;   // a new one is added
    const bool number = utils::is_double(a.second);
    std::string theirs;
    bool same;
    if (f.attribute_is_string("/parameters", a.first)) {
      theirs = f.read_string_attribute("/parameters", a.first);
      same = !number && theirs == a.second;
    } else {
      const double v = f.read_attribute("/parameters", a.first);
      theirs = number_text(v);
      same = number && std::stod(a.second) == v;
    }
    if (!same) return "its parameter " + a.first + " is " + theirs + ", this run's is " + a.second;
  }
  // A number the file holds that this fix would have written otherwise
  auto differs = [&](const std::string &object, const std::string &name, double mine, const std::string &what) {
    if (!f.has_attribute(object, name) || f.attribute_is_string(object, name)) return std::string();
    const double v = f.read_attribute(object, name);
    return v == mine ? std::string() : "its " + what + " is " + number_text(v) + ", this run's is " + number_text(mine);
  };
  std::vector<std::pair<std::string, int>> series;   // path, width
  if (agg) {
    if (!f.exists("/stats")) return "it has no statistics (/stats) and this fix writes them (stats keyword)";
    std::string why = differs("/stats", "every", stats_every, "statistics interval");
    if (!why.empty()) return why;
    series.emplace_back("/stats/step", 0);
    series.emplace_back("/stats/time", 0);
    for (int k = 0; k < ComputeAgglomerate::N_SCALARS; k++)
      series.emplace_back(std::string("/stats/") + ComputeAgglomerate::vector_name(k), 0);
    series.emplace_back("/stats/size_histogram", agg->histogram_bins());
    if (agg->has_radial() != f.exists("/stats/radial"))
      return agg->has_radial() ? "it has no radial profiles and compute " + compute_id + " has radial sections"
                               : "it has radial profiles and compute " + compute_id + " has no radial sections";
    if (agg->has_radial()) {
      const auto &r = agg->radial_sections();
      for (const auto &c : {std::make_pair("R", r.R), std::make_pair("c1", r.c1), std::make_pair("c2", r.c2)}) {
        why = differs("/stats/radial", c.first, c.second, std::string("radial sections' ") + c.first);
        if (!why.empty()) return why;
      }
      const std::string norm = agg->normalised_by_volume() ? "volume" : "sections";
      if (f.has_attribute("/stats/radial", "norm") && f.attribute_is_string("/stats/radial", "norm") &&
          f.read_string_attribute("/stats/radial", "norm") != norm)
        return "its radial profiles are normalised by " + f.read_string_attribute("/stats/radial", "norm") +
               ", this run's by " + norm;
      for (int c = ComputeAgglomerate::C_PARTICLES; c < ComputeAgglomerate::N_COLS; c++)
        series.emplace_back(std::string("/stats/radial/") + ComputeAgglomerate::array_name(c), r.nbins);
    }
  } else if (f.exists("/stats")) {
    return "it has statistics (/stats) and this fix has no stats keyword";
  }
  if (snapshot_every && f.exists("/snapshots")) {
    const std::string why = differs("/snapshots", "every", snapshot_every, "snapshot interval");
    if (!why.empty()) return why;
  }
  keep = 0;
  std::vector<double> steps, times;
  if (agg) {
    steps = f.read_series("/stats/step");
    times = f.read_series("/stats/time");
    keep = std::find_if(steps.begin(), steps.end(), [&](double s) { return s >= double(start); }) - steps.begin();
    for (const auto &s : series) {
      if (!f.exists(s.first)) return "it has no " + s.first;
      try {
        keep = std::min(keep, f.open_series(s.first, s.second, s.first == "/stats/step"));
      } catch (std::exception &e) {
        return e.what();
      }
    }
    keep = std::min<std::uint64_t>(keep, times.size());
  }
  // The snapshots: the step from the group's name (a group a kill left without its attributes
  // or datasets is dropped as unfinished).
  std::vector<std::string> drop;
  if (f.exists("/snapshots")) {
    for (const std::string &name : f.children("/snapshots")) {
      const std::string g = "/snapshots/" + name;
      char *end = nullptr;
      const long long step = std::strtoll(name.c_str(), &end, 10);
      const bool whole = end && *end == '\0' && f.has_attribute(g, "time") && f.exists(g + "/id");
      if (!whole || step >= start)
        drop.push_back(g);
      else
        snaps.push_back({bigint(step), f.read_attribute(g, "time"), bigint(f.extent(g + "/id"))});
    }
    std::sort(snaps.begin(), snaps.end(), [](const Snap &a, const Snap &b) { return a.step < b.step; });
  }
  // The time goes on from the last kept record at its step size (LAMMPS before 2023 restarts the
  // time at 0 with read_restart; where it restores it, the offset is round-off).
  bigint last_step = -1;
  double last_time = 0.0, dt_before = f.has_attribute("/", "timestep") ? f.read_attribute("/", "timestep") : update->dt;
  if (keep > 0) {
    last_step = bigint(steps[keep - 1]);
    last_time = times[keep - 1];
    if (keep > 1 && steps[keep - 1] > steps[keep - 2])
      dt_before = (times[keep - 1] - times[keep - 2]) / (steps[keep - 1] - steps[keep - 2]);
  }
  if (!snaps.empty() && snaps.back().step > last_step) {
    last_step = snaps.back().step;
    last_time = snaps.back().time;
  }
  // Checked: now the file is changed.
  changing = true;
  for (const auto &s : series) f.truncate(s.first, keep);
  for (const std::string &g : drop) f.remove(g);
  if (snapshot_every && !f.exists("/snapshots")) {
    f.group("/snapshots");
    f.attribute("/snapshots", "every", double(snapshot_every));
  }
  f.group("/parameters");
  for (const auto &a : attributes) {
    if (f.has_attribute("/parameters", a.first)) continue;
    if (utils::is_double(a.second))
      f.attribute("/parameters", a.first, std::stod(a.second));
    else
      f.attribute("/parameters", a.first, a.second);
  }
  f.flush();
  if (last_step >= 0) {
    time_offset = 0.0;
    time_offset = last_time + double(start - last_step) * dt_before - sim_time();
  }
  return "";
}

// Appending: rank 0 alone checks and shortens the file (a one-rank file: HDF5's parallel
// shrinking of datasets was seen to hang two ranks), then every rank opens it and its series.
void FixJkrflowHDF5::open_to_append()
{
  std::string why;
  std::uint64_t keep = 0;
  if (comm->me == 0) {
    bool changing = false;
    try {
      jkrflow::h5::File solo(filename, MPI_COMM_SELF, jkrflow::h5::File::Mode::append);
      if (update->ntimestep == 0 && solo.exists("/stats/step") && solo.extent("/stats/step") > 0)
        why = "this run starts at step 0 and would drop every record of it: remove the file, or leave "
              "'append yes' out to write a new one";
      else
        why = continue_layout(solo, keep, changing);
      if (!why.empty()) why += "; the file is left as it is";
    } catch (std::exception &e) {
      why = std::string(e.what()) + (changing ? "; the file may have been changed" : "; the file is left as it is");
    }
  }
  int n = int(why.size());
  MPI_Bcast(&n, 1, MPI_INT, 0, world);
  why.resize(n);
  MPI_Bcast(&why[0], n, MPI_CHAR, 0, world);
  if (!why.empty())
    error->all(FLERR, "fix jkrflow/hdf5: cannot append to {}: {}", filename, why);
  std::vector<double> packed{double(keep), time_offset, double(snaps.size())};
  for (const Snap &s : snaps) packed.insert(packed.end(), {double(s.step), s.time, double(s.n)});
  int m = int(packed.size());
  MPI_Bcast(&m, 1, MPI_INT, 0, world);
  packed.resize(m);
  MPI_Bcast(packed.data(), m, MPI_DOUBLE, 0, world);
  time_offset = packed[1];
  snaps.clear();
  for (int k = 0; k < int(packed[2]); k++)
    snaps.push_back({bigint(packed[3 + 3 * k]), packed[4 + 3 * k], bigint(packed[5 + 3 * k])});
  guarded("opening the file to append to", [&] {
    file = std::make_unique<jkrflow::h5::File>(filename, world, jkrflow::h5::File::Mode::append);
    if (agg) {
      file->open_series("/stats/step", 0, true);
      file->open_series("/stats/time", 0);
      for (int k = 0; k < ComputeAgglomerate::N_SCALARS; k++)
        file->open_series(std::string("/stats/") + ComputeAgglomerate::vector_name(k), 0);
      file->open_series("/stats/size_histogram", agg->histogram_bins());
      if (agg->has_radial())
        for (int c = ComputeAgglomerate::C_PARTICLES; c < ComputeAgglomerate::N_COLS; c++)
          file->open_series(std::string("/stats/radial/") + ComputeAgglomerate::array_name(c), agg->radial_sections().nbins);
    }
  });
  if (xdmf && comm->me == 0) write_xdmf();   // the snapshots kept (none: an empty collection)
  if (comm->me == 0)
    utils::logmesg(lmp, "fix jkrflow/hdf5: appending to {} from step {}: {} statistics records and {} snapshots "
                   "before it kept; time {:.10g} (LAMMPS's + {:.10g})\n", filename, update->ntimestep, keep, snaps.size(),
                   sim_time(), time_offset);
}

void FixJkrflowHDF5::setup(int)
{
  if (!initialised) {
    if (!file) {
      open_to_append();
    } else {
      guarded("writing the layout", [&] { open_layout(); });
    }
    initialised = true;
  }
  end_of_step();
}

void FixJkrflowHDF5::end_of_step()
{
  const bigint step = update->ntimestep;
  if (agg && step % stats_every == 0 && step != last_stats) {
    guarded("writing statistics", [&] { write_stats(); });
    last_stats = step;
  }
  if (snapshot_every && step % snapshot_every == 0 && step != last_snapshot) {
    guarded("writing a snapshot", [&] { write_snapshot(); });
    last_snapshot = step;
  }
}

void FixJkrflowHDF5::write_stats()
{
  agg->compute_vector();
  auto &f = *file;
  const double step = double(update->ntimestep), t = sim_time();
  f.append("/stats/step", &step);
  f.append("/stats/time", &t);
  for (int k = 0; k < ComputeAgglomerate::N_SCALARS; k++)
    f.append(std::string("/stats/") + ComputeAgglomerate::vector_name(k), &agg->vector[k]);
  f.append("/stats/size_histogram", agg->vector + ComputeAgglomerate::N_SCALARS);
  if (agg->has_radial()) {
    agg->compute_array();
    const int nb = agg->radial_sections().nbins;
    std::vector<double> row(nb);
    for (int c = ComputeAgglomerate::C_PARTICLES; c < ComputeAgglomerate::N_COLS; c++) {
      for (int k = 0; k < nb; k++) row[k] = agg->array[k][c];
      f.append(std::string("/stats/radial/") + ComputeAgglomerate::array_name(c), row.data());
    }
  }
  f.flush();
}

void FixJkrflowHDF5::write_snapshot()
{
  if (agg) agg->compute_peratom();
  const int nlocal = atom->nlocal;
  const int *mask = atom->mask;
  std::vector<std::int64_t> id, aid, size, dep;
  std::vector<double> x, v, r;
  for (int i = 0; i < nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    id.push_back(atom->tag[i]);
    for (int c = 0; c < 3; c++) {
      x.push_back(atom->x[i][c]);
      v.push_back(atom->v[i][c]);
    }
    r.push_back(atom->radius[i]);
    if (agg) {
      aid.push_back(std::int64_t(agg->array_atom[i][0]));
      size.push_back(std::int64_t(agg->array_atom[i][1]));
      dep.push_back(std::int64_t(agg->array_atom[i][2]));
    }
  }
  const std::uint64_t n = id.size();
  std::uint64_t offset = 0, total = 0;
  MPI_Exscan(&n, &offset, 1, MPI_UINT64_T, MPI_SUM, world);
  if (comm->me == 0) offset = 0;
  MPI_Allreduce(&n, &total, 1, MPI_UINT64_T, MPI_SUM, world);
  // A rank without particles still takes part in the collective writes; HDF5 wants a buffer.
  const double dz = 0.0;
  const std::int64_t iz = 0;
  auto dptr = [&](const std::vector<double> &a) { return a.empty() ? &dz : a.data(); };
  auto iptr = [&](const std::vector<std::int64_t> &a) { return a.empty() ? &iz : a.data(); };

  auto &f = *file;
  const bigint step = update->ntimestep;
  const std::string g = snapshot_path(step);
  f.group(g);
  f.attribute(g, "step", double(step));
  f.attribute(g, "time", sim_time());
  f.write_blocks(g + "/id", iptr(id), n, 0, offset, total);
  f.write_blocks(g + "/position", dptr(x), n, 3, offset, total);
  f.write_blocks(g + "/velocity", dptr(v), n, 3, offset, total);
  f.write_blocks(g + "/radius", dptr(r), n, 0, offset, total);
  if (agg) {
    f.write_blocks(g + "/agglomerate", iptr(aid), n, 0, offset, total);
    f.write_blocks(g + "/size", iptr(size), n, 0, offset, total);
    f.write_blocks(g + "/deposited", iptr(dep), n, 0, offset, total);
  }
  f.flush();
  snaps.push_back({step, sim_time(), bigint(total)});
  if (xdmf && comm->me == 0) write_xdmf();
}

// The XDMF companion lists every snapshot as one time of a temporal collection of point clouds
// whose data stay in the HDF5 file. Written whole to a temporary file and renamed, so a reader
// never sees half of it.
void FixJkrflowHDF5::write_xdmf() const
{
  const std::size_t slash = filename.rfind('/');
  const std::string h5 = slash == std::string::npos ? filename : filename.substr(slash + 1);
  const std::string tmp = xdmfname + ".tmp";
  {
    std::ofstream out(tmp);
    out << "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n <Domain>\n"
        << "  <Grid Name=\"particles\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
    for (const Snap &s : snaps) {
      const std::string g = h5 + ":" + snapshot_path(s.step);
      const std::string n = std::to_string(s.n);
      auto item = [&](const std::string &ds, const std::string &dims, bool integer) {
        return "<DataItem Dimensions=\"" + dims + "\" NumberType=\"" + (integer ? "Int" : "Float") +
               "\" Precision=\"8\" Format=\"HDF\">" + g + "/" + ds + "</DataItem>";
      };
      auto attr = [&](const std::string &ds, bool vector, bool integer) {
        out << "    <Attribute Name=\"" << ds << "\" AttributeType=\"" << (vector ? "Vector" : "Scalar")
            << "\" Center=\"Node\">" << item(ds, vector ? n + " 3" : n, integer) << "</Attribute>\n";
      };
      char time[32];
      std::snprintf(time, sizeof(time), "%.17g", s.time);
      out << "   <Grid Name=\"step " << s.step << "\" GridType=\"Uniform\">\n"
          << "    <Time Value=\"" << time << "\"/>\n"
          << "    <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << n << "\" NodesPerElement=\"1\"/>\n"
          << "    <Geometry GeometryType=\"XYZ\">" << item("position", n + " 3", false) << "</Geometry>\n";
      attr("velocity", true, false);
      attr("radius", false, false);
      attr("id", false, true);
      if (agg) {
        attr("agglomerate", false, true);
        attr("size", false, true);
        attr("deposited", false, true);
      }
      out << "   </Grid>\n";
    }
    out << "  </Grid>\n </Domain>\n</Xdmf>\n";
    if (!out) error->warning(FLERR, "fix jkrflow/hdf5: cannot write {}", tmp);
  }
  if (std::rename(tmp.c_str(), xdmfname.c_str()) != 0)
    error->warning(FLERR, "fix jkrflow/hdf5: cannot rename {} to {}", tmp, xdmfname);
}
