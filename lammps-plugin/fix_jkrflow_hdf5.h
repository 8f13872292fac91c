/* -*- c++ -*- -------------------------------------------------------------
   jkrflow: fix jkrflow/hdf5 — one self-describing parallel-HDF5 file per run: the time series of
   compute agglomerate (statistics, size histogram, radial C_r/C), particle snapshots written
   collectively, the run's parameters as attributes, and an XDMF companion for ParaView.
------------------------------------------------------------------------- */
#pragma once

#include "fix.h"

#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace jkrflow {
namespace h5 {
class File;
}
}  // namespace jkrflow

namespace LAMMPS_NS {

class FixJkrflowHDF5 : public Fix {
 public:
  FixJkrflowHDF5(class LAMMPS *, int, char **);
  ~FixJkrflowHDF5() override;

  int setmask() override;
  void init() override;
  void setup(int) override;
  void end_of_step() override;

 private:
  std::string filename, xdmfname;
  std::unique_ptr<jkrflow::h5::File> file;
  std::string compute_id;
  class ComputeAgglomerate *agg;
  int stats_every, snapshot_every;
  bool xdmf;
  bool append;   // continue an existing file's series (a run continued from a restart file)
  double time_offset;   // added to LAMMPS's time when appending (see continue_layout)
  std::vector<std::pair<std::string, std::string>> attributes;   // name, value as given
  bool initialised;
  bigint last_stats, last_snapshot;
  struct Snap { bigint step; double time; bigint n; };
  std::vector<Snap> snaps;

  void open_layout();
  void open_to_append();
  std::string continue_layout(jkrflow::h5::File &f, std::uint64_t &keep, bool &changing);   // "" or why not
  void write_stats();
  void write_snapshot();
  void write_xdmf() const;
  double sim_time() const;
  template <class F> void guarded(const char *what, F &&f);
};

}  // namespace LAMMPS_NS
