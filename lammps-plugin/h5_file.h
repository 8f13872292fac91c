// jkrflow: a small parallel-HDF5 writer (MPI-IO driver) for run output: attributes, time series
// that grow by one row per record, and datasets written collectively in per-rank blocks.
// No LAMMPS types; every call is collective over the file's communicator unless noted.
// Errors throw std::runtime_error naming the file and the object.
#pragma once

#include <mpi.h>

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace jkrflow {
namespace h5 {

class File {
 public:
  // Creates (truncates) path. The file keeps the default (1.8-compatible) format: a file whose
  // writer was killed opens with the records flushed before the kill.
  File(const std::string &path, MPI_Comm comm);
  ~File();
  File(const File &) = delete;
  File &operator=(const File &) = delete;

  void flush();
  void group(const std::string &path);   // creates it and any missing parents
  void attribute(const std::string &object, const std::string &name, double value);
  void attribute(const std::string &object, const std::string &name, const std::string &value);
  void attribute(const std::string &object, const std::string &name, const std::vector<double> &value);

  // Time series: an extendible dataset of rows of `width` values (width 0: a 1-D series).
  // append() adds one row; its values are taken from rank 0.
  void series(const std::string &path, int width, bool integer = false);
  void append(const std::string &path, const double *row);
  std::uint64_t rows(const std::string &path) const { return nrows.at(path); }

  // A dataset of `total` rows of `width` values (width 0: 1-D) of which this rank writes
  // `nlocal` rows starting at row `offset` (offsets from an exclusive scan of nlocal).
  void write_blocks(const std::string &path, const double *data, std::uint64_t nlocal, int width,
                    std::uint64_t offset, std::uint64_t total);
  void write_blocks(const std::string &path, const std::int64_t *data, std::uint64_t nlocal, int width,
                    std::uint64_t offset, std::uint64_t total);

  const std::string &path() const { return name; }

 private:
  std::string name;
  MPI_Comm comm;
  int rank;
  std::int64_t file;   // hid_t (kept out of this header so its users need not see hdf5.h)
  std::map<std::string, std::uint64_t> nrows;
  std::map<std::string, int> widths;
  std::map<std::string, bool> integers;

  void write_blocks_typed(const std::string &path, const void *data, bool integer, std::uint64_t nlocal,
                          int width, std::uint64_t offset, std::uint64_t total);
};

}  // namespace h5
}  // namespace jkrflow
