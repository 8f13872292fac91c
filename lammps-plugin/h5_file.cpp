// jkrflow: parallel-HDF5 writer (see h5_file.h).
#include "h5_file.h"

#include <hdf5.h>
#include <unistd.h>

#include <algorithm>
#include <stdexcept>
#include <type_traits>

static_assert(std::is_same<hid_t, std::int64_t>::value, "h5_file.h stores hid_t as int64_t (HDF5 >= 1.10)");

namespace jkrflow {
namespace h5 {

namespace {

// Closes an HDF5 identifier at the end of a scope.
struct Id {
  hid_t id;
  herr_t (*close)(hid_t);
  Id(hid_t i, herr_t (*c)(hid_t)) : id(i), close(c) {}
  ~Id()
  {
    if (id >= 0) close(id);
  }
  operator hid_t() const { return id; }
};

[[noreturn]] void fail(const std::string &file, const std::string &what)
{
  throw std::runtime_error("HDF5 file " + file + ": " + what);
}

hid_t check(hid_t id, const std::string &file, const std::string &what)
{
  if (id < 0) fail(file, what);
  return id;
}

hid_t collective()
{
  hid_t p = H5Pcreate(H5P_DATASET_XFER);
  H5Pset_dxpl_mpio(p, H5FD_MPIO_COLLECTIVE);
  return p;
}

hid_t open_object(hid_t file, const std::string &object)
{
  return H5Oopen(file, object.c_str(), H5P_DEFAULT);
}

}  // namespace

File::File(const std::string &path, MPI_Comm c, Mode mode) : name(path), comm(c), rank(0), file(-1)
{
  MPI_Comm_rank(comm, &rank);
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);   // errors are reported by the exceptions below
  Id fapl(H5Pcreate(H5P_FILE_ACCESS), H5Pclose);
  H5Pset_fapl_mpio(fapl, comm, MPI_INFO_NULL);
  H5Pset_all_coll_metadata_ops(fapl, true);
  H5Pset_coll_metadata_write(fapl, true);
  int there = 0;   // decided on rank 0, so that every rank opens the same way
  if (mode == Mode::append && rank == 0) there = access(path.c_str(), F_OK) == 0;
  MPI_Bcast(&there, 1, MPI_INT, 0, comm);
  if (there) {
    file = H5Fopen(path.c_str(), H5F_ACC_RDWR, fapl);
    if (file < 0) fail(path, "exists but cannot be opened to append to it (not an HDF5 file, or not writable)");
    was_there = true;
  } else {
    file = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl);
    if (file < 0) fail(path, "cannot be created (check the folder exists and is writable)");
  }
}

File::~File()
{
  if (file >= 0) H5Fclose(file);
}

void File::flush()
{
  if (H5Fflush(file, H5F_SCOPE_GLOBAL) < 0) fail(name, "flush failed");
}

void File::group(const std::string &path)
{
  if (H5Lexists(file, path.c_str(), H5P_DEFAULT) > 0) return;
  Id lcpl(H5Pcreate(H5P_LINK_CREATE), H5Pclose);
  H5Pset_create_intermediate_group(lcpl, 1);
  Id g(check(H5Gcreate2(file, path.c_str(), lcpl, H5P_DEFAULT, H5P_DEFAULT), name, "cannot create group " + path),
       H5Gclose);
}

void File::attribute(const std::string &object, const std::string &attr, double value)
{
  attribute(object, attr, std::vector<double>{value});
}

void File::attribute(const std::string &object, const std::string &attr, const std::vector<double> &value)
{
  Id obj(check(open_object(file, object), name, "no object " + object), H5Oclose);
  const hsize_t n = value.size();
  Id space(n == 1 ? H5Screate(H5S_SCALAR) : H5Screate_simple(1, &n, nullptr), H5Sclose);
  Id a(check(H5Acreate2(obj, attr.c_str(), H5T_NATIVE_DOUBLE, space, H5P_DEFAULT, H5P_DEFAULT), name,
             "cannot create attribute " + object + "@" + attr),
       H5Aclose);
  if (H5Awrite(a, H5T_NATIVE_DOUBLE, value.data()) < 0) fail(name, "cannot write attribute " + attr);
}

void File::attribute(const std::string &object, const std::string &attr, const std::string &value)
{
  Id obj(check(open_object(file, object), name, "no object " + object), H5Oclose);
  Id type(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(type, value.empty() ? 1 : value.size());
  H5Tset_strpad(type, H5T_STR_NULLPAD);
  Id space(H5Screate(H5S_SCALAR), H5Sclose);
  Id a(check(H5Acreate2(obj, attr.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT), name,
             "cannot create attribute " + object + "@" + attr),
       H5Aclose);
  const std::string padded = value.empty() ? std::string(1, '\0') : value;
  if (H5Awrite(a, type, padded.data()) < 0) fail(name, "cannot write attribute " + attr);
}

void File::series(const std::string &path, int width, bool integer)
{
  const int rank_ = width > 0 ? 2 : 1;
  hsize_t dims[2] = {0, hsize_t(width)}, maxdims[2] = {H5S_UNLIMITED, hsize_t(width)};
  hsize_t chunk[2] = {64, hsize_t(width > 0 ? width : 1)};
  Id space(H5Screate_simple(rank_, dims, maxdims), H5Sclose);
  Id dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
  H5Pset_chunk(dcpl, rank_, chunk);
  Id lcpl(H5Pcreate(H5P_LINK_CREATE), H5Pclose);
  H5Pset_create_intermediate_group(lcpl, 1);
  Id d(check(H5Dcreate2(file, path.c_str(), integer ? H5T_NATIVE_INT64 : H5T_NATIVE_DOUBLE, space, lcpl, dcpl,
                        H5P_DEFAULT),
             name, "cannot create dataset " + path),
       H5Dclose);
  nrows[path] = 0;
  widths[path] = width;
  integers[path] = integer;
}

void File::append(const std::string &path, const double *row)
{
  const hsize_t n = nrows.at(path);
  const int width = widths.at(path);
  const int rank_ = width > 0 ? 2 : 1;
  Id d(check(H5Dopen2(file, path.c_str(), H5P_DEFAULT), name, "no dataset " + path), H5Dclose);
  hsize_t dims[2] = {n + 1, hsize_t(width)};
  if (H5Dset_extent(d, dims) < 0) fail(name, "cannot extend " + path);
  Id fspace(H5Dget_space(d), H5Sclose);
  hsize_t start[2] = {n, 0}, count[2] = {1, hsize_t(width > 0 ? width : 1)};
  Id mspace(H5Screate_simple(rank_, count, nullptr), H5Sclose);
  if (rank == 0) {
    H5Sselect_hyperslab(fspace, H5S_SELECT_SET, start, nullptr, count, nullptr);
  } else {
    H5Sselect_none(fspace);
    H5Sselect_none(mspace);
  }
  Id xfer(collective(), H5Pclose);
  herr_t status;
  if (integers.at(path)) {
    std::vector<std::int64_t> ints(count[1]);
    for (hsize_t k = 0; k < count[1]; k++) ints[k] = std::int64_t(row[k]);
    status = H5Dwrite(d, H5T_NATIVE_INT64, mspace, fspace, xfer, ints.data());
  } else {
    status = H5Dwrite(d, H5T_NATIVE_DOUBLE, mspace, fspace, xfer, row);
  }
  if (status < 0) fail(name, "cannot write a row of " + path);
  nrows[path] = n + 1;
}

bool File::exists(const std::string &path) const
{
  return path == "/" || H5Lexists(file, path.c_str(), H5P_DEFAULT) > 0;
}

std::uint64_t File::open_series(const std::string &path, int width, bool integer)
{
  Id d(check(H5Dopen2(file, path.c_str(), H5P_DEFAULT), name, "no dataset " + path), H5Dclose);
  Id space(H5Dget_space(d), H5Sclose);
  const int nd = H5Sget_simple_extent_ndims(space);
  const int want = width > 0 ? 2 : 1;
  hsize_t dims[2] = {0, 0}, maxdims[2] = {0, 0};
  if (nd == want) H5Sget_simple_extent_dims(space, dims, maxdims);
  if (nd != want || maxdims[0] != H5S_UNLIMITED || (width > 0 && dims[1] != hsize_t(width))) {
    const std::string found = nd == want && width > 0 ? "rows of " + std::to_string(dims[1]) + " values"
                                                       : std::to_string(nd) + "-D";
    fail(name, path + " is not a series of " +
                   (width > 0 ? "rows of " + std::to_string(width) + " values" : std::string("single values")) +
                   " (found " + found + ")");
  }
  nrows[path] = dims[0];
  widths[path] = width;
  integers[path] = integer;
  return dims[0];
}

std::vector<double> File::read_series(const std::string &path) const
{
  Id d(check(H5Dopen2(file, path.c_str(), H5P_DEFAULT), name, "no dataset " + path), H5Dclose);
  Id space(H5Dget_space(d), H5Sclose);
  const hssize_t n = H5Sget_simple_extent_npoints(space);
  std::vector<double> v(n > 0 ? std::size_t(n) : 0);
  if (!v.empty() && H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) < 0)
    fail(name, "cannot read " + path);
  return v;
}

void File::truncate(const std::string &path, std::uint64_t rows)
{
  Id d(check(H5Dopen2(file, path.c_str(), H5P_DEFAULT), name, "no dataset " + path), H5Dclose);
  hsize_t dims[2] = {rows, hsize_t(widths.at(path))};
  if (H5Dset_extent(d, dims) < 0) fail(name, "cannot shorten " + path);
  nrows[path] = rows;
}

void File::remove(const std::string &path)
{
  if (H5Ldelete(file, path.c_str(), H5P_DEFAULT) < 0) fail(name, "cannot remove " + path);
}

std::vector<std::string> File::children(const std::string &group) const
{
  Id g(check(H5Gopen2(file, group.c_str(), H5P_DEFAULT), name, "no group " + group), H5Gclose);
  H5G_info_t info;
  if (H5Gget_info(g, &info) < 0) fail(name, "cannot list " + group);
  std::vector<std::string> names;
  for (hsize_t i = 0; i < info.nlinks; i++) {
    const ssize_t len = H5Lget_name_by_idx(g, ".", H5_INDEX_NAME, H5_ITER_INC, i, nullptr, 0, H5P_DEFAULT);
    if (len < 0) fail(name, "cannot list " + group);
    std::string s(std::size_t(len) + 1, '\0');
    H5Lget_name_by_idx(g, ".", H5_INDEX_NAME, H5_ITER_INC, i, &s[0], s.size(), H5P_DEFAULT);
    s.resize(std::size_t(len));
    names.push_back(s);
  }
  return names;
}

bool File::has_attribute(const std::string &object, const std::string &attr) const
{
  if (!exists(object)) return false;
  Id obj(check(open_object(file, object), name, "no object " + object), H5Oclose);
  return H5Aexists(obj, attr.c_str()) > 0;
}

bool File::attribute_is_string(const std::string &object, const std::string &attr) const
{
  Id a(check(H5Aopen_by_name(file, object.c_str(), attr.c_str(), H5P_DEFAULT, H5P_DEFAULT), name,
             "no attribute " + object + "@" + attr),
       H5Aclose);
  Id type(H5Aget_type(a), H5Tclose);
  return H5Tget_class(type) == H5T_STRING;
}

double File::read_attribute(const std::string &object, const std::string &attr) const
{
  Id a(check(H5Aopen_by_name(file, object.c_str(), attr.c_str(), H5P_DEFAULT, H5P_DEFAULT), name,
             "no attribute " + object + "@" + attr),
       H5Aclose);
  Id space(H5Aget_space(a), H5Sclose);
  std::vector<double> v(std::max<hssize_t>(1, H5Sget_simple_extent_npoints(space)));
  if (H5Aread(a, H5T_NATIVE_DOUBLE, v.data()) < 0) fail(name, "cannot read attribute " + object + "@" + attr);
  return v[0];
}

std::string File::read_string_attribute(const std::string &object, const std::string &attr) const
{
  Id a(check(H5Aopen_by_name(file, object.c_str(), attr.c_str(), H5P_DEFAULT, H5P_DEFAULT), name,
             "no attribute " + object + "@" + attr),
       H5Aclose);
  Id type(H5Aget_type(a), H5Tclose);
  if (H5Tget_class(type) != H5T_STRING || H5Tis_variable_str(type) > 0)
    fail(name, "attribute " + object + "@" + attr + " is not a fixed-length string");
  std::string s(H5Tget_size(type), '\0');
  if (H5Aread(a, type, &s[0]) < 0) fail(name, "cannot read attribute " + object + "@" + attr);
  s.resize(s.find_last_not_of('\0') == std::string::npos ? 0 : s.find_last_not_of('\0') + 1);
  return s;
}

std::uint64_t File::extent(const std::string &dataset) const
{
  Id d(check(H5Dopen2(file, dataset.c_str(), H5P_DEFAULT), name, "no dataset " + dataset), H5Dclose);
  Id space(H5Dget_space(d), H5Sclose);
  const int nd = H5Sget_simple_extent_ndims(space);
  if (nd < 1) return 1;
  std::vector<hsize_t> dims(nd);
  H5Sget_simple_extent_dims(space, dims.data(), nullptr);
  return dims[0];
}

void File::write_blocks(const std::string &path, const double *data, std::uint64_t nlocal, int width,
                        std::uint64_t offset, std::uint64_t total)
{
  write_blocks_typed(path, data, false, nlocal, width, offset, total);
}

void File::write_blocks(const std::string &path, const std::int64_t *data, std::uint64_t nlocal, int width,
                        std::uint64_t offset, std::uint64_t total)
{
  write_blocks_typed(path, data, true, nlocal, width, offset, total);
}

void File::write_blocks_typed(const std::string &path, const void *data, bool integer, std::uint64_t nlocal,
                              int width, std::uint64_t offset, std::uint64_t total)
{
  const int rank_ = width > 0 ? 2 : 1;
  const hid_t type = integer ? H5T_NATIVE_INT64 : H5T_NATIVE_DOUBLE;
  hsize_t dims[2] = {total, hsize_t(width)};
  Id fspace(H5Screate_simple(rank_, dims, nullptr), H5Sclose);
  Id lcpl(H5Pcreate(H5P_LINK_CREATE), H5Pclose);
  H5Pset_create_intermediate_group(lcpl, 1);
  Id d(check(H5Dcreate2(file, path.c_str(), type, fspace, lcpl, H5P_DEFAULT, H5P_DEFAULT), name,
             "cannot create dataset " + path),
       H5Dclose);
  hsize_t start[2] = {offset, 0}, count[2] = {nlocal, hsize_t(width > 0 ? width : 1)};
  hsize_t mdims[2] = {nlocal > 0 ? nlocal : 1, count[1]};
  Id mspace(H5Screate_simple(rank_, mdims, nullptr), H5Sclose);
  if (nlocal > 0) {
    H5Sselect_hyperslab(fspace, H5S_SELECT_SET, start, nullptr, count, nullptr);
  } else {
    H5Sselect_none(fspace);
    H5Sselect_none(mspace);
  }
  Id xfer(collective(), H5Pclose);
  if (H5Dwrite(d, type, mspace, fspace, xfer, data) < 0) fail(name, "cannot write " + path);
}

}  // namespace h5
}  // namespace jkrflow
