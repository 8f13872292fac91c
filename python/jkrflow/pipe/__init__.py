"""The periodic pipe of the paper (Hærvig et al. 2018): its case, mesh, flow and statistics.

    case   the case from the dimensionless groups (Table 2): every physical value, pipe.in, the
           particles and the OpenFOAM case in cfd/ (python3 -m jkrflow.pipe.case)
    mesh   the O-grid mesh (Table 1) as a blockMeshDict (python3 -m jkrflow.pipe.mesh)
    flow   the initial fluid field and the single-phase spin-up (python3 -m jkrflow.pipe.flow)
    stats  the flow statistics of a run: U+(y+), u_tau, Re_tau, rho(s), tau_L (python3 -m jkrflow.pipe.stats)
    dns    the pipe DNS reference profiles (El Khoury et al. 2013, in jkrflow/data/pipe_dns) and
           the fidelity of an LES against them (python3 -m jkrflow.pipe.dns)
    demo   the main job: a small coupled pipe case, start to figures (python3 -m jkrflow.pipe.demo)

`from jkrflow import pipe` gives them as pipe.case, pipe.mesh, ... The OpenFOAM case's dictionaries
are the files under templates/, laid out as the case is (system/controlDict, 0/U, ...), which
pipe.template fills.
"""
import importlib
import pathlib
import string

MODULES = ("case", "demo", "dns", "flow", "mesh", "stats")
TEMPLATES = pathlib.Path(__file__).with_name("templates")


def __getattr__(name):
    # Each module loads on first use, not with the package: python3 -m jkrflow.pipe.case then runs
    # the one module it names instead of finding it imported already.
    if name in MODULES:
        return importlib.import_module(f"{__name__}.{name}")
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def template(path, **values):
    """The text of templates/`path` with its placeholders ($name, ${name}; $$ is a literal $, as
    OpenFOAM's own $macros must be written there) filled from values: string.Template's substitute,
    so a placeholder without a value raises KeyError."""
    return string.Template((TEMPLATES / path).read_text()).substitute(values)
