"""Reading the HDF5 file that `fix jkrflow/hdf5` writes (one per run).

Layout (doc/fix_jkrflow_hdf5.rst): root attributes (versions, units, timestep, nprocs),
/parameters (attributes: the case's dimensionless groups and physical values), /stats (time series
of compute agglomerate: step, time, the scalars, size_histogram, radial/...), /snapshots/<step>
(id, position, velocity, radius, agglomerate, size, deposited).
"""
import pathlib

import h5py
import numpy as np

SCALARS = ("n_agglomerates", "fraction_in_agglomerates", "mean_size", "max_size", "fraction_deposited",
           "n_particles", "n_contacts", "n_deposited_agglomerates")
RADIAL = ("C_particles", "C_agglomerates", "particles", "agglomerates")


def _value(v):
    if isinstance(v, bytes):
        return v.decode()
    if isinstance(v, np.ndarray) and v.shape == ():
        return v.item()
    return v


def find_file(path):
    """The run's HDF5 file: path itself, or the single *.h5 file in the folder path."""
    path = pathlib.Path(path)
    if path.is_dir():
        files = sorted(path.glob("*.h5"))
        if len(files) != 1:
            raise FileNotFoundError(f"jkrflow: expected one .h5 file in {path}, found {len(files)}")
        return files[0]
    if not path.exists():
        raise FileNotFoundError(f"jkrflow: no file {path}")
    return path


class Run:
    """Everything of one run file, read at once (the statistics are small); snapshots on demand."""

    def __init__(self, path):
        self.path = find_file(path)
        with h5py.File(self.path, "r") as f:
            self.attrs = {k: _value(v) for k, v in f.attrs.items()}
            self.params = {k: _value(v) for k, v in f["parameters"].attrs.items()} if "parameters" in f else {}
            self.stats, self.radial, self.radial_attrs = {}, {}, {}
            if "stats" in f:
                s = f["stats"]
                self.stats = {k: s[k][()] for k in s if isinstance(s[k], h5py.Dataset)}
                if "radial" in s:
                    self.radial = {k: s["radial"][k][()] for k in s["radial"]}
                    self.radial_attrs = {k: _value(v) for k, v in s["radial"].attrs.items()}
            self.snapshot_steps = sorted(int(k) for k in f["snapshots"]) if "snapshots" in f else []

    @property
    def name(self):
        return self.path.parent.name if self.path.parent.name else self.path.stem

    def t_plus(self):
        """t+ = t U/D of every record when the parameters give U and D (bulk velocity, pipe
        diameter), else None."""
        U, D = self.params.get("U"), self.params.get("D")
        if U is None or D is None:
            return None
        return self.stats["time"] * float(U) / float(D)

    def time_axis(self):
        """(values, label) for plots: t+ when known, else the time in s."""
        tp = self.t_plus()
        if tp is not None:
            return tp, r"$t^+ = tU/D$"
        return self.stats["time"], "$t$ (s)"

    def snapshot(self, step):
        """The particles of one snapshot, sorted by ID: a dict of arrays."""
        with h5py.File(self.path, "r") as f:
            g = f["snapshots"][f"{step:012d}"]
            data = {k: g[k][()] for k in g}
        order = np.argsort(data["id"])
        return {k: v[order] for k, v in data.items()}

    def r_edges(self):
        return np.asarray(self.radial_attrs["r_edges"])


def load(path):
    return Run(path)
