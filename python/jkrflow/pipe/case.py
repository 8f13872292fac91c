"""A periodic pipe case from the paper's dimensionless groups (Hærvig et al. 2018, §2.4, §3.3,
Table 2): every physical value for LAMMPS and OpenFOAM, printed with the groups it reproduces,
and a complete case folder (pipe.in, the particles, the OpenFOAM case in cfd/, params.json).

    /usr/bin/python3 -m jkrflow.pipe.case --row 8 --mesh medium -o CASE
    /usr/bin/python3 -m jkrflow.pipe.case --St-e 1 --Ad 0.01 --mesh m60k -o CASE

Groups: Re = U D/nu, eps = d_p/D, St_e = chi eps^2 Re/18 (chi = rho_p/rho_f), lambda = E/(rho_p U^2)
with E the effective modulus of a particle pair (1/E = 2 (1 - nu_p^2)/E_p), Ad = gamma/(rho_p U^2 d_p),
e, phi = n_p V_p/V_pipe. Time steps: D/(U dt_CFD) = 160, dt_CFD/dt_DEM = 500 (§3.3). With
--stiffness-reduction f the groups are the real material's and LAMMPS runs with f E and
gamma f^(2/5) (eq. 23, pair_style jkr/rolling stiffness_reduction); Table 2's lambda and Ad are
the already reduced values the paper ran (f = 1).
"""
import argparse
import dataclasses
import json
import math
import pathlib

from jkrflow import particles, pipe


@dataclasses.dataclass(frozen=True)
class Groups:
    Re: float = 1.0e4
    eps: float = 0.005
    St_e: float = 1.0
    lam: float = 500.0
    Ad: float = 0.05
    e: float = 0.3
    phi: float = 1.0e-3
    hysteresis: float = 0.5         # adhesion hysteresis, Delta gamma / gamma (§2.3.2)
    mu_s: float = 0.3               # sliding friction (not given in the paper)
    nu_p: float = 0.3               # Poisson's ratio of the particles and the wall (not given)
    length_over_d: float = 4.0
    stiffness_reduction: float = 1.0

    def check(self):
        for name in ("Re", "eps", "St_e", "lam", "phi", "length_over_d"):
            if not getattr(self, name) > 0:
                raise ValueError(f"{name} must be > 0 (got {getattr(self, name)})")
        if self.Ad < 0:
            raise ValueError(f"Ad must be >= 0 (got {self.Ad})")
        if not 0 < self.e <= 1:
            raise ValueError(f"e must lie in (0, 1] (got {self.e})")
        if not 0 < self.phi < 0.3:
            raise ValueError(f"phi must lie in (0, 0.3) (got {self.phi})")
        if not 0 < self.stiffness_reduction <= 1:
            raise ValueError(f"stiffness_reduction must lie in (0, 1] (got {self.stiffness_reduction})")
        if not 0 <= self.nu_p < 0.5:
            raise ValueError(f"nu_p must lie in [0, 0.5) (got {self.nu_p})")


def table2():
    """The paper's Table 2: row number -> (Groups, LES mesh)."""
    rows = {}
    for x in range(7):
        st = 0.4 * 2**x
        for first, mesh in ((1, "coarse"), (8, "medium"), (15, "fine")):
            rows[first + x] = (Groups(St_e=st, lam=500.0, Ad=0.05), mesh)
        rows[22 + x] = (Groups(St_e=st, lam=5000.0, Ad=0.05 * 10 ** 0.4), "medium")
        rows[29 + x] = (Groups(St_e=1.0, lam=500.0, Ad=0.001 * 2**x), "medium")
        rows[36 + x] = (Groups(St_e=st, lam=500.0, Ad=0.0), "medium")
    return rows


@dataclasses.dataclass(frozen=True)
class Fluid:
    rho: float = 1.2        # air at about 20 C (kg/m3)
    mu: float = 1.8e-5      # (Pa s)


CFD_PER_D_OVER_U = 160     # D/(U dt_CFD), §3.3
DEM_PER_CFD = 500          # dt_CFD/dt_DEM, §3.3


DAMPING = {   # pair_style jkr/rolling's damping conventions (doc/pair_jkr_rolling.rst)
    "hertz": "damping hertz: the paper's S_n = 2E sqrt(R delta_n) (eq. 16) and S_t = 8G sqrt(R delta_n) (eq. 17)",
    "contact": "damping contact: S_n = 2E a with the JKR contact radius a (not the paper's eq. 16)",
}


def physical(g, fluid=Fluid(), D=2.0e-3, cfd_per_tplus=CFD_PER_D_OVER_U, dem_per_cfd=DEM_PER_CFD):
    """Every physical value of the case (SI) from the groups, the fluid and the pipe diameter;
    cfd_per_tplus = D/(U dt_CFD) and dem_per_cfd = dt_CFD/dt_DEM (one exchange per CFD step) are
    the paper's unless given."""
    g.check()
    if not (cfd_per_tplus > 0 and int(dem_per_cfd) == dem_per_cfd and dem_per_cfd >= 1):
        raise ValueError(f"cfd_per_tplus must be > 0 and dem_per_cfd a whole number >= 1 (got {cfd_per_tplus}, "
                         f"{dem_per_cfd})")
    dem_per_cfd = int(dem_per_cfd)
    nu = fluid.mu / fluid.rho
    U = g.Re * nu / D
    d = g.eps * D
    rho_p = 18 * g.St_e / (g.eps**2 * g.Re) * fluid.rho
    E_eff = g.lam * rho_p * U**2
    L = g.length_over_d * D
    n_p = max(int(round(1.5 * g.phi * L * D**2 / d**3)), 1)   # phi pi D^2 L/4 / (pi d^3/6)
    dt_cfd = D / (cfd_per_tplus * U)
    return {
        "D": D, "L": L, "R": D / 2, "U": U, "rho_f": fluid.rho, "mu_f": fluid.mu, "nu_f": nu,
        "d_p": d, "rho_p": rho_p, "E_eff": E_eff, "E_p": 2 * (1 - g.nu_p**2) * E_eff, "nu_p": g.nu_p,
        "gamma": g.Ad * rho_p * U**2 * d, "e": g.e, "mu_s": g.mu_s, "hysteresis": g.hysteresis,
        "n_p": n_p, "dt_cfd": dt_cfd, "dt_dem": dt_cfd / dem_per_cfd, "steps_per_exchange": dem_per_cfd,
        "stiffness_reduction": g.stiffness_reduction,
        "tau_p": rho_p * d**2 / (18 * fluid.mu), "tau_e": D / U,
    }


def groups_of(p):
    """The groups a set of physical values reproduces (the inverse of physical())."""
    Re = p["U"] * p["D"] / p["nu_f"]
    eps = p["d_p"] / p["D"]
    chi = p["rho_p"] / p["rho_f"]
    V_p = math.pi / 6 * p["d_p"] ** 3
    return {
        "Re": Re, "eps": eps, "St_e": chi * eps**2 * Re / 18, "St_e_direct": p["tau_p"] / p["tau_e"],
        "lam": p["E_eff"] / (p["rho_p"] * p["U"] ** 2), "Ad": p["gamma"] / (p["rho_p"] * p["U"] ** 2 * p["d_p"]),
        "e": p["e"], "phi": p["n_p"] * V_p / (math.pi / 4 * p["D"] ** 2 * p["L"]),
        "D_over_U_dt_cfd": p["D"] / (p["U"] * p["dt_cfd"]), "dt_cfd_over_dt_dem": p["dt_cfd"] / p["dt_dem"],
    }


# The paper's tau_L = 0.138 D/U (its St_e/St_L pairs), for the printed St_L.
TAU_L_OVER_D_U = 0.138


def summary(g, p, mesh, re_tau):
    rg = groups_of(p)
    res = mesh.resolution(p["D"], re_tau)
    lines = [
        f"groups:   Re = {rg['Re']:.6g}  eps = {rg['eps']:.6g}  St_e = {rg['St_e']:.6g}  "
        f"(St_L ~ {rg['St_e'] / TAU_L_OVER_D_U:.3g})  lambda = {rg['lam']:.6g}  Ad = {rg['Ad']:.6g}  "
        f"e = {rg['e']:.6g}  phi = {rg['phi']:.6g}",
        f"fluid:    rho_f = {p['rho_f']:.6g} kg/m3  mu = {p['mu_f']:.6g} Pa s  U = {p['U']:.6g} m/s  "
        f"D = {p['D']:.6g} m  L = {p['L']:.6g} m",
        f"particles: n_p = {p['n_p']}  d_p = {p['d_p']:.6g} m  rho_p = {p['rho_p']:.6g} kg/m3  "
        f"E_p = {p['E_p']:.6g} Pa (nu {p['nu_p']}; effective {p['E_eff']:.6g})  gamma = {p['gamma']:.6g} J/m2  "
        f"tau_p = {p['tau_p']:.6g} s",
        f"steps:    dt_CFD = {p['dt_cfd']:.6g} s (D/(U dt) = {rg['D_over_U_dt_cfd']:.6g})  "
        f"dt_DEM = {p['dt_dem']:.6g} s (x {rg['dt_cfd_over_dt_dem']:.6g})",
        f"mesh:     (N_theta, N_r, N_x) = ({mesh.n_theta}, {mesh.n_r}, {mesh.n_x}), {mesh.cells} cells; at "
        f"Re_tau = {re_tau:.0f}: wall cell dr+ = {res['dr_wall+']:.3g}, R dtheta+ = {res['dtheta+']:.3g}, "
        f"dx+ = {res['dx+']:.3g}",
    ]
    from jkrflow import les_study
    lines.append("flow:     " + les_study.fidelity_text(mesh, g.Re, round(1 / (p["dt_cfd"] * p["U"] / p["D"]))))
    if g.stiffness_reduction != 1:
        f = g.stiffness_reduction
        lines.append(f"stiffness reduction {f}: LAMMPS runs with lambda = {g.lam * f:.6g}, "
                     f"Ad = {g.Ad * f ** 0.4:.6g} (eq. 24)")
    return "\n".join(lines)


# The mesh of a custom case (not a Table 2 row): the finest L/D = 4 mesh of the LES study
# (bench/les_study: Re_tau within 14 % of the pipe DNS, 58 s per t+ on 2 CFD ranks); the targets
# (5 %) need ~0.6 M cells for Re_tau, see examples/pipe/README.md.
DEFAULT_MESH = "m177k"


def blasius_re_tau(Re):
    """Re_tau = (Re/2) sqrt(f/8) with Blasius' f = 0.316 Re^-1/4 (Blasius 1913)."""
    return Re / 2 * math.sqrt(0.316 * Re**-0.25 / 8)


# --- the case folder

PIPE_IN = """# jkrflow periodic pipe: {title}
# Groups: {groups}
# Generated by jkrflow.pipe.case (params.json holds every value). Run from this folder:
#   lmp -in pipe.in [-var tplus T] [-var plugin /path/to/jkrflow.so] [-var solver /path/to/lesDemFoam]
#       [-var foamenv /path/to/openfoam/etc/bashrc] [-var scheme lagged] [-var resume STEP]
# (the defaults below are the tools found when the case was written). A run that stopped continues
# from its latest restart file restart.STEP: lmp -in pipe.in -var resume STEP (same t+: it ends
# where the whole run would; pipe.h5's series go on from STEP).
variable plugin index {plugin}
variable solver index {solver}
variable foamenv index {foamenv}         # sourced before the solver starts (OpenFOAM's environment)
variable ncfd   index {ncfd}
variable tplus  index {tplus}             # run length in t+ = t U/D
variable scheme index sequential          # coupling: sequential (the paper's) or lagged (fix cfd/couple doc)
variable vinit  index 0                   # rms of random start velocities per component (m/s); 0: at rest (§3.3)
variable resume index 0                   # STEP: continue from restart.STEP; 0: a fresh start
variable restart_every index {restart_every}   # DEM steps between restart files restart.STEP (t+ = {restart_plus:g}; 0: none)
variable U      equal {U!r}
variable D      equal {D!r}
variable dt     equal {dt_dem!r}
variable nsteps equal round(v_tplus*v_D/(v_U*v_dt)/{every})*{every}

plugin load ${{plugin}}
if "${{resume}} == 0" then &
   "units       si" &
   "atom_style  sphere" &
   "atom_modify map array" &
   "boundary    p f f" &
   "read_data   particles.data" &
   "variable    h5append string no" &
else &
   "read_restart restart.${{resume}}" &
   "variable    h5append string yes"
comm_modify vel yes
variable    vx atom v_vinit*normal(0.0,1.0,{seed})
variable    vy atom v_vinit*normal(0.0,1.0,{seed1})
variable    vz atom v_vinit*normal(0.0,1.0,{seed2})
if "${{resume}} == 0" then "velocity    all set v_vx v_vy v_vz"
neighbor    {skin!r} bin
neigh_modify delay 0 every 1 check yes binsize {bin!r}
atom_modify sort 1000 {bin!r}

# {damping_note}
pair_style  jkr/rolling{reduction} damping {damping}
pair_coeff  * * E {E_p!r} nu {nu_p!r} e {e!r} mu {mu_s!r} gamma {gamma!r}{hyst}
# The wall: the particles' material. Its radius is the mesh's inscribed one, R cos(pi/N_theta),
# so every particle centre stays inside the faceted CFD mesh.
fix         wall all wall/jkr E {E_p!r} nu {nu_p!r} e {e!r} mu {mu_s!r} gamma {gamma!r}{hyst} cylinder x 0.0 0.0 {R_wall!r}
fix         cpl all cfd/couple every {every} solver ${{solver}} nprocs ${{ncfd}} case cfd force ff environment ${{foamenv}} &
            scheme ${{scheme}}
fix         ff all fluid/force rho {rho_f!r} mu {mu_f!r} field fix cpl drag bso lift_shear {lift} lift_rotation {lift} torque yes
fix         integrate all nve/sphere
timestep    ${{dt}}

compute     agg all agglomerate radial x 0.0 0.0 {R_wall!r} 10 histogram 20
fix         out all jkrflow/hdf5 pipe.h5 stats agg {stats_every} snapshot {snap_every} &
            attribute Re {Re!r} attribute eps {eps!r} attribute St_e {St_e!r} attribute lambda {lam!r} &
            attribute Ad {Ad!r} attribute e {e!r} attribute phi {phi!r} attribute U ${{U}} attribute D ${{D}} &
            attribute d_p {d_p!r} attribute gamma {gamma!r} attribute scene pipe append ${{h5append}}
variable    tp equal step*dt*v_U/v_D
thermo_style custom step v_tp c_agg[1] c_agg[2] c_agg[3] c_agg[5] cpuremain
thermo_modify flush yes
thermo      {every}
if "${{restart_every}} > 0" then "restart ${{restart_every}} restart.*"
run         ${{nsteps}} upto
print       "jkrflow coupling: $(f_cpl[1]:%.0f) exchanges, $(f_cpl[2]:%.4g) s in them, of which $(f_cpl[3]:%.4g) s waiting for the CFD side and $(f_cpl[4]:%.4g) s packing and routing"
"""


def foam_header(cls, obj):
    """The FoamFile line the templates start with, for a dictionary written without a template (the
    LES study's laminar turbulenceProperties)."""
    return f"FoamFile {{ version 2.0; format ascii; class {cls}; object {obj}; }}\n"


# The CFD step's linear solvers, by name (bench/cfd_settings.py measures each against a reference
# solved to 1e-10 on the demo mesh and 1e-9 on the medium one, on the pipe's own LES): the fvSolution
# solvers block, and whether the mesh's cells are renumbered (renumberMesh, after blockMesh) so that
# GAMG's agglomeration follows the bandwidth-reduced order (half the p iterations on these O-grids).
#   "fast" (default): renumbered; p GAMG GaussSeidel to relTol 0.05 on the first corrector and 0.01
#       on the final one (tolerance 1e-6); U symGaussSeidel 1e-6. On the medium mesh 8.6 s per step
#       against the study's 26.6, error 2.7e-5 of the fluctuations after 6 steps against the
#       study's 1.0e-4 (bench/tables/cfd_settings_medium.md); coupled, the final corrector's local
#       continuity error is 2 % of the particles' volume source there (examples/pipe/README.md).
#   "fast_pfinal0.05": the final corrector to relTol 0.05 as well: 7.1 s per step, error 3.9e-5,
#       but coupled on the medium mesh a continuity error of 14 % of the particles' volume source;
#       for single-phase runs (the LES study's m89k_LUST_WALE_fast_pfinal0.05 gave the statistics
#       of "fast").
#   "study": what the LES study (bench/les_study) ran: not renumbered, the final corrector solved
#       to 1e-6 absolute (relTol 0).
SOLVERS = {
    "fast": ("""solvers
{
    p      { solver GAMG; smoother GaussSeidel; tolerance 1e-6; relTol 0.05; }
    pFinal { $p; relTol 0.01; }
    "(U|UFinal)" { solver smoothSolver; smoother symGaussSeidel; tolerance 1e-6; relTol 0; }
}
""", True),
    "fast_pfinal0.05": ("""solvers
{
    p      { solver GAMG; smoother GaussSeidel; tolerance 1e-6; relTol 0.05; }
    pFinal { $p; }
    "(U|UFinal)" { solver smoothSolver; smoother symGaussSeidel; tolerance 1e-6; relTol 0; }
}
""", True),
    "study": ("""solvers
{
    p      { solver GAMG; smoother GaussSeidel; tolerance 1e-6; relTol 0.05; }
    pFinal { $p; relTol 0; }
    "(U|UFinal)" { solver smoothSolver; smoother symGaussSeidel; tolerance 1e-6; relTol 0; }
}
""", False),
}


def solvers_id(name):
    """A preset's name with a fingerprint of its fvSolution text: a preset edited between a spin-up
    or summary and a resume (as 'fast' was when its final corrector went from relTol 0.01 to 0.05
    and back) gives another spin-up and a summary that no longer matches, not a silent mix."""
    import hashlib
    text, renumber = SOLVERS[name]
    return f"{name}-{hashlib.sha1((text + str(renumber)).encode()).hexdigest()[:8]}"


def prepared_tag(ncfd, solvers):
    """What a kept, prepared case was made for: its ranks, their decomposition and the solvers'
    fingerprint (a bench reuses a kept case only when all three match)."""
    return f"{ncfd}_cfd_ranks_{'x'.join(map(str, split(ncfd)))}_{solvers_id(solvers)}"


def split(ncfd):
    """The ranks per direction of the pipe's decomposition: the cross-section (y, z) is cut, never
    the axis. A cut across x puts the two halves of the periodic inlet/outlet pair on different
    ranks (processorCyclic patches), and OpenFOAM v1912 is then not the serial solver: on the demo
    mesh, 6 PISO steps split along x differed from serial by 1.3e-2 of the velocity fluctuations
    (the flow changed by 0.23 in them), with a net continuity error of 6e-7 per step, independent of
    the pressure tolerance; split across y they agree to 3e-12 (tests/openfoam/test_pipe_parallel.py).
    Any ncfd: the largest divisor b <= sqrt(ncfd) of it, (1, ncfd/b, b)."""
    if ncfd < 1:
        raise ValueError(f"ncfd must be >= 1 (got {ncfd})")
    b = max(d for d in range(1, int(math.isqrt(ncfd)) + 1) if ncfd % d == 0)
    return (1, ncfd // b, b)


def decompose_par_dict(ncfd):
    nx, ny, nz = split(ncfd)
    # simple sorts on coordinates turned by a small angle (delta 0.001), so a cut plane of y or z
    # that is not a grid line still parts some inlet cells from their outlet twins: the constraint
    # puts each cyclic face pair's cells on one rank whatever the method does.
    return pipe.template("system/decomposeParDict", ranks=ncfd, nx=nx, ny=ny, nz=nz)


def decompose(cfd, ncfd, latest=False, timeout=3600):
    """Decompose the pipe case for ncfd ranks (decomposePar, the decomposition of split()); an
    ncfd of 1 only writes the dictionary. Raises if a periodic pair was cut all the same."""
    from jkrflow import foam
    cfd = pathlib.Path(cfd)
    (cfd / "system" / "decomposeParDict").write_text(decompose_par_dict(ncfd))
    if ncfd == 1:
        return
    foam.run("decomposePar", cfd, ["-force"] + (["-latestTime"] if latest else []), log=cfd / "log.decomposePar",
             timeout=timeout)
    cut = foam.processor_cyclic_faces(cfd)
    if cut:
        raise RuntimeError(f"jkrflow: decomposePar cut the periodic pair in {cfd} ({cut} processorCyclic faces): "
                           "OpenFOAM v1912 does not then give the serial solution; decompose the cross-section only")


def foam_files(p, mesh, ncfd, spinup_plus, average_plus, write_plus, solvers="fast", coupling="implicit",
               volume_fraction="divided"):
    """The OpenFOAM case's dictionaries (path -> text), their templates (templates/) filled, for
    lesDemFoam: WALE LES, PISO with 2 correctors (§2.1), meanVelocityForce at U, second-order
    schemes, the fluid's time step; a standalone run (the spin-up) ends at t+ = spinup + average,
    and the field average of U and the centreline probe (for rho(s), eq. 25) start at t+ = spinup."""
    D, U, dt = p["D"], p["U"], p["dt_cfd"]
    tau_e = D / U
    total = spinup_plus + average_plus
    if total > 0:   # the last field is written at the end (a coupled run starts from it)
        write_plus = total / math.ceil(total / write_plus - 1e-9)
    f = {}
    f["system/blockMeshDict"] = pipe.mesh.block_mesh_dict(mesh, D)
    f["system/controlDict"] = pipe.template(
        "system/controlDict", end_time=repr(total * tau_e), dt=repr(dt), write_interval=repr(write_plus * tau_e),
        write_plus=write_plus, average_start=repr(spinup_plus * tau_e), centre_x=repr(p["L"] / 2))
    f["system/fvSchemes"] = pipe.template("system/fvSchemes")
    # the preset's text as it is (its fingerprint, solvers_id), less the line break the template has
    f["system/fvSolution"] = pipe.template("system/fvSolution", solvers=SOLVERS[solvers][0].rstrip("\n"))
    f["system/decomposeParDict"] = decompose_par_dict(ncfd)
    f["constant/transportProperties"] = pipe.template("constant/transportProperties", nu=repr(p["nu_f"]))
    f["constant/turbulenceProperties"] = pipe.template("constant/turbulenceProperties")
    f["constant/fvOptions"] = pipe.template("constant/fvOptions", U=repr(U))
    f["constant/demCouplingProperties"] = pipe.template(
        "constant/demCouplingProperties", coupling=coupling, volume_fraction=volume_fraction,
        coupling_whose="the paper" if coupling == "implicit" else "not the paper",
        volume_fraction_whose="the paper" if volume_fraction == "divided" else "not the paper")
    f["0/U"] = pipe.template("0/U", U=repr(U))
    f["0/p"] = pipe.template("0/p")
    f["0/nut"] = pipe.template("0/nut")
    return f


def tool_paths():
    """The plugin, solver and OpenFOAM environment a case's pipe.in starts with: those of this
    repository's build (or JKRFLOW_PLUGIN, JKRFLOW_LESDEMFOAM, OPENFOAM_BASHRC) when they exist,
    else bare names for -var to override."""
    from jkrflow import foam, lammps
    try:
        plugin = lammps.plugin_path()
    except FileNotFoundError:
        plugin = "jkrflow.so"
    try:
        solver = foam.solver_executable()
    except FileNotFoundError:
        solver = "lesDemFoam"
    if not pathlib.Path(foam.BASHRC).exists():
        import sys
        print(f"jkrflow.pipe.case: warning: OpenFOAM's environment {foam.BASHRC} does not exist: give pipe.in "
              "-var foamenv /path/to/etc/bashrc (or set OPENFOAM_BASHRC before writing the case)", file=sys.stderr)
    return {"plugin": plugin, "solver": solver, "foamenv": foam.BASHRC}


def write_case(out, g, mesh, fluid=Fluid(), D=2.0e-3, ncfd=1, tplus=10.0, seed=2018, lift=True,
               title="custom", spinup_plus=40.0, average_plus=0.0, solvers="fast", cfd_per_tplus=CFD_PER_D_OVER_U,
               dem_per_cfd=DEM_PER_CFD, coupling="implicit", damping="hertz", volume_fraction="divided",
               restart_plus=10.0):
    """Write the case folder `out` and return (physical values, summary text). The knobs besides
    the groups: cfd_per_tplus = D/(U dt_CFD), dem_per_cfd = dt_CFD/dt_DEM, coupling (lesDemFoam's
    momentumCoupling: implicit, the paper's, or explicit), volume_fraction (its volumeFraction: divided,
    the paper's, or centred), damping (pair_style jkr/rolling's: hertz,
    the paper's eq. 16, or contact), lift (shear and rotational lift on or off); restart_plus: the
    t+ between restart files (0: none), so that a stopped run continues (pipe.in's resume)."""
    out = pathlib.Path(out)
    if solvers not in SOLVERS:
        raise ValueError(f"solvers '{solvers}' is not one of {sorted(SOLVERS)}")
    if coupling not in ("implicit", "explicit"):
        raise ValueError(f"coupling '{coupling}' is not implicit or explicit")
    if volume_fraction not in ("divided", "centred"):
        raise ValueError(f"volume_fraction '{volume_fraction}' is not divided or centred")
    if damping not in DAMPING:
        raise ValueError(f"damping '{damping}' is not one of {sorted(DAMPING)}")
    p = physical(g, fluid, D, cfd_per_tplus, dem_per_cfd)
    if abs(mesh.length_over_d - g.length_over_d) > 1e-12:
        mesh = dataclasses.replace(mesh, length_over_d=g.length_over_d)
    re_tau = blasius_re_tau(g.Re)
    R_wall = p["R"] * math.cos(math.pi / mesh.n_theta)
    x = particles.random_in_pipe(p["n_p"], p["d_p"], R_wall, p["L"], seed=seed)
    out.mkdir(parents=True, exist_ok=True)
    hb = 1.02 * p["R"]
    particles.write_data(out / "particles.data", x, p["d_p"], p["rho_p"], ((0.0, p["L"]), (-hb, hb), (-hb, hb)))
    every = p["steps_per_exchange"]
    if restart_plus < 0:
        raise ValueError(f"restart_plus = {restart_plus!r} must be >= 0 (0: no restart files)")
    # restart files at exchanges only (fix cfd/couple writes the fluid's fields with them)
    restart_every = every * max(1, round(restart_plus * cfd_per_tplus)) if restart_plus > 0 else 0
    text = PIPE_IN.format(restart_every=restart_every, restart_plus=restart_every / (every * cfd_per_tplus),
        **tool_paths(), title=title, groups=f"Re {g.Re:g}, eps {g.eps:g}, St_e {g.St_e:g}, lambda {g.lam:g}, Ad {g.Ad:g}, "
                            f"e {g.e:g}, phi {g.phi:g}", ncfd=ncfd, tplus=tplus, U=p["U"], D=p["D"],
        dt_dem=p["dt_dem"], every=every, damping=damping, damping_note=DAMPING[damping], skin=0.3 * p["d_p"], bin=2.6 * p["d_p"],
        reduction="" if g.stiffness_reduction == 1 else f" stiffness_reduction {g.stiffness_reduction!r}",
        E_p=p["E_p"], nu_p=p["nu_p"], e=p["e"], mu_s=p["mu_s"], gamma=p["gamma"],
        hyst=f" hysteresis {p['hysteresis']!r}" if p["gamma"] > 0 else "", R_wall=R_wall, rho_f=p["rho_f"],
        mu_f=p["mu_f"], lift="yes" if lift else "no", stats_every=every * max(1, round(cfd_per_tplus / 10)),
        snap_every=every * max(1, round(10 * cfd_per_tplus)), Re=g.Re, eps=g.eps, St_e=g.St_e, lam=g.lam, Ad=g.Ad, phi=g.phi,
        d_p=p["d_p"], seed=seed, seed1=seed + 1, seed2=seed + 2)
    (out / "pipe.in").write_text(text)
    for rel, body in foam_files(p, mesh, ncfd, spinup_plus, average_plus, 10.0, solvers, coupling,
                                volume_fraction).items():
        path = out / "cfd" / rel
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(body)
    text = summary(g, p, mesh, re_tau)
    params = {"title": title, "groups": dataclasses.asdict(g), "physical": p, "reproduced": groups_of(p),
              "mesh": dataclasses.asdict(mesh), "cells": mesh.cells, "R_wall": R_wall, "re_tau_blasius": re_tau,
              "fluid": dataclasses.asdict(fluid), "seed": seed,
              "cfd_solvers": solvers, "renumber_mesh": SOLVERS[solvers][1], "cfd_per_tplus": cfd_per_tplus,
              "dem_per_cfd": p["steps_per_exchange"], "momentum_coupling": coupling, "volume_fraction": volume_fraction, "damping": damping,
              "lift": lift, "restart_every": restart_every}
    (out / "params.json").write_text(json.dumps(params, indent=1) + "\n")
    (out / "summary.txt").write_text(text + "\n")
    return p, text


def main(argv=None):
    ap = argparse.ArgumentParser(prog="jkrflow.pipe.case", description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter, epilog=__doc__.split("\n\n", 1)[1])
    ap.add_argument("-o", "--output", required=True, help="the case folder to write")
    ap.add_argument("--row", type=int, help="a row of the paper's Table 2 (1-42): its groups and mesh")
    d = Groups()
    for name, flag in (("Re", "--Re"), ("eps", "--eps"), ("St_e", "--St-e"), ("lam", "--lambda"), ("Ad", "--Ad"),
                       ("e", "--e"), ("phi", "--phi"), ("hysteresis", "--hysteresis"), ("mu_s", "--mu-s"),
                       ("nu_p", "--nu-p"), ("length_over_d", "--length"),
                       ("stiffness_reduction", "--stiffness-reduction")):
        ap.add_argument(flag, dest=name, type=float, help=f"default {getattr(d, name)!r} (or the row's)")
    ap.add_argument("--mesh", choices=sorted(pipe.mesh.PRESETS), help="mesh preset (default: the row's, else m177k: the finest L/D 4 mesh the LES "
                         "study measured, bench/les_study)")
    ap.add_argument("--cells", type=int, nargs=3, metavar=("N_THETA", "N_R", "N_X"), help="mesh cell counts")
    ap.add_argument("--expansion", type=float, help="radial cell-to-cell ratio toward the wall")
    ap.add_argument("--D", type=float, default=2.0e-3, help="pipe diameter (m, default 2e-3: d_p = 10 um at eps 0.005)")
    ap.add_argument("--rho-f", type=float, default=Fluid.rho, help="fluid density (default air, 1.2 kg/m3)")
    ap.add_argument("--mu-f", type=float, default=Fluid.mu, help="fluid viscosity (default air, 1.8e-5 Pa s)")
    ap.add_argument("--ncfd", type=int, default=1, help="CFD ranks (decomposePar simple across the cross-section)")
    ap.add_argument("--tplus", type=float, default=10.0, help="particle run length in t+ = tU/D (pipe.in default)")
    ap.add_argument("--spinup", type=float, default=40.0, help="single-phase spin-up length in t+ (default 40)")
    ap.add_argument("--average", type=float, default=0.0,
                    help="then average U (fieldAverage, centreline probe) over this many t+ (default 0)")
    ap.add_argument("--seed", type=int, default=2018)
    ap.add_argument("--no-lift", action="store_true", help="drag and torque only")
    ap.add_argument("--cfd-per-tplus", type=float, default=CFD_PER_D_OVER_U,
                    help=f"CFD steps per D/U (default {CFD_PER_D_OVER_U}, the paper's)")
    ap.add_argument("--dem-per-cfd", type=int, default=DEM_PER_CFD,
                    help=f"DEM steps per CFD step, one exchange each (default {DEM_PER_CFD}, the paper's)")
    ap.add_argument("--coupling", choices=("implicit", "explicit"), default="implicit",
                    help="the momentum exchange in the fluid (default implicit, the paper's eq. 3)")
    ap.add_argument("--volume-fraction", choices=("divided", "centred"), default="divided",
                    help="how a particle loads the cells: divided (default, the paper's 29 sub-volumes) or centred")
    ap.add_argument("--damping", choices=sorted(DAMPING), default="hertz",
                    help="the contact damping's stiffness (default hertz, the paper's eq. 16)")
    ap.add_argument("--solvers", choices=sorted(SOLVERS), default="fast",
                    help="the CFD linear solver settings (default fast: renumbered mesh, p correctors to relTol "
                         "0.05 and 0.01; fast_pfinal0.05: the final one to 0.05 too (single phase); study: the LES "
                         "study's, the final corrector to 1e-6 absolute)")
    ap.add_argument("--restart-plus", type=float, default=10.0,
                    help="t+ between restart files restart.STEP, from which a stopped run continues with "
                         "lmp -in pipe.in -var resume STEP (default 10; 0: none)")
    a = ap.parse_args(argv)
    base, mesh_name, title = Groups(), DEFAULT_MESH, "custom"
    if a.row is not None:
        rows = table2()
        if a.row not in rows:
            ap.error(f"--row must be 1..{max(rows)} (got {a.row})")
        base, mesh_name = rows[a.row]
        title = f"Table 2, row {a.row}"
    changes = {f.name: getattr(a, f.name) for f in dataclasses.fields(Groups) if getattr(a, f.name, None) is not None}
    g = dataclasses.replace(base, **changes)
    mesh = pipe.mesh.PRESETS[a.mesh or mesh_name]
    if a.cells:
        mesh = dataclasses.replace(mesh, n_theta=a.cells[0], n_r=a.cells[1], n_x=a.cells[2])
    if a.expansion:
        mesh = dataclasses.replace(mesh, expansion=a.expansion)
    try:
        _, text = write_case(a.output, g, mesh, Fluid(a.rho_f, a.mu_f), a.D, a.ncfd, a.tplus, a.seed,
                             not a.no_lift, title, a.spinup, a.average, a.solvers, a.cfd_per_tplus, a.dem_per_cfd,
                             a.coupling, a.damping, a.volume_fraction, a.restart_plus)
    except ValueError as err:
        raise SystemExit(f"jkrflow.pipe.case: {err}")
    print(f"{title} -> {a.output}\n{text}")


if __name__ == "__main__":
    main()
