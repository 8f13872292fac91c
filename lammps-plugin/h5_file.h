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
  // create: creates (truncates) path. append: opens path for writing when it exists (a killed
  // writer's file included), else creates it; existed() tells which. The file keeps the default
  // (1.8-compatible) format: a file whose writer was killed opens with the records flushed
  // before the kill.
  enum class Mode { create, append };
  File(const std::string &path, MPI_Comm comm, Mode mode = Mode::create);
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

  // Reading back an existing file (append mode); every rank reads the same values.
  bool existed() const { return was_there; }
  bool exists(const std::string &path) const;
  // An existing series made writable: returns its rows; throws if it is not a series of `width`.
  std::uint64_t open_series(const std::string &path, int width, bool integer = false);
  std::vector<double> read_series(const std::string &path) const;   // a 1-D series, every row
  void truncate(const std::string &path, std::uint64_t rows);       // a series keeps its first rows
  void remove(const std::string &path);                             // unlinks an object
  std::vector<std::string> children(const std::string &group) const;
  bool has_attribute(const std::string &object, const std::string &name) const;
  bool attribute_is_string(const std::string &object, const std::string &name) const;
  double read_attribute(const std::string &object, const std::string &name) const;   // a number
  std::string read_string_attribute(const std::string &object, const std::string &name) const;
  std::uint64_t extent(const std::string &dataset) const;            // its rows (first dimension)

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
  bool was_there = false;
  std::map<std::string, std::uint64_t> nrows;
  std::map<std::string, int> widths;
  std::map<std::string, bool> integers;

  void write_blocks_typed(const std::string &path, const void *data, bool integer, std::uint64_t nlocal,
                          int width, std::uint64_t offset, std::uint64_t total);
};

}  // namespace h5
}  // namespace jkrflow
