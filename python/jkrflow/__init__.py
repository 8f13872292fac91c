"""jkrflow: adhesive particles in turbulent flow (LAMMPS plugin + OpenFOAM LES).

Python side: case generation, post-processing and plots. Runs under Debian's /usr/bin/python3
(numpy, h5py, matplotlib from apt).
"""

__version__ = "0.1.0"
