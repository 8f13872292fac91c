"""compute agglomerate on constructed configurations whose agglomerates are known exactly
(issue 5): chains across a periodic boundary and across the MPI rank boundary, a ring, wall
deposition, isolated particles, contacts in tension, on 1 and 2 ranks; and the radial profile of
uniformly random particles in a pipe."""
import math

import numpy as np
import pytest

from jkrflow import lammps, theory

D = 1.0e-5            # particle diameter
S = 0.999 * D         # centre distance of touching particles (overlap 10 nm > 0: contact forms)
L = 1.0e-4            # half box width
E, NU, GAMMA = 1.0e8, 0.3, 0.05

HEAD = lammps.preamble("-1e-4 1e-4 -1e-4 1e-4 -1e-4 1e-4", "p p f", processors="${px} 1 1", newton="${newton}") + """
neighbor    2.0e-6 bin
neigh_modify delay 0
"""
MATERIAL = f"E {E} nu {NU} e 0.5 mu 0.3 gamma {GAMMA} hysteresis 0.5"


def wrap(x):
    return (x + L) % (2 * L) - L


def scene():
    """Components as lists of unwrapped positions, plus which touch the wall z = -L."""
    r = D / 2
    zw = -L + r - 1e-9                           # 1 nm into the wall
    ring_c, ring_r = (5e-5, -2e-5, 0.0), S / (2 * math.sin(math.pi / 8))
    comps = [
        ("periodic chain", [(L - 1.5 * S + k * S, -5e-5, 5e-5) for k in range(5)], False),
        ("rank-split chain", [(-1.5 * S + k * S, 5e-5, 5e-5) for k in range(4)], False),
        ("ring", [(ring_c[0] + ring_r * math.cos(k * math.pi / 4), ring_c[1] + ring_r * math.sin(k * math.pi / 4), 0.0)
                  for k in range(8)], False),
        ("wall dimer", [(-5e-5, -5e-5, zw), (-5e-5, -5e-5, zw + S)], True),
        ("free dimer", [(-5e-5, 5e-5, -2e-5), (-5e-5, 5e-5 + S, -2e-5)], False),
        ("wall single", [(5e-5, 5e-5, zw)], True),
        ("isolated", [(-7e-5, 0.0, 7e-5)], False),
        ("isolated", [(0.0, -7e-5, -5e-5)], False),
        ("isolated", [(3e-5, 8e-5, 8e-5)], False),
    ]
    return comps


def run_scene(tmp_path, nprocs, newton="on"):
    comps = scene()
    lines = []
    for _, atoms, _ in comps:
        for x, y, z in atoms:
            lines.append(f"create_atoms 1 single {wrap(x)!r} {wrap(y)!r} {z!r}")
    nvec = 8 + 10
    text = HEAD + "\n".join(lines) + f"""
set         type 1 diameter {D}
set         type 1 density 2500
pair_style  jkr/rolling
pair_coeff  * * {MATERIAL}
fix         wall all wall/jkr E rigid nu 0.3 e 0.5 mu 0.3 gamma {GAMMA} hysteresis 0.5 zplane -1e-4 NULL
compute     agg all agglomerate radial z 0.0 0.0 1.5e-4 10 histogram 10
thermo_style custom step c_agg[1] c_agg[2] c_agg[1][1]
dump        d all custom 1 agg.dump id c_agg[1] c_agg[2] c_agg[3]
dump_modify d sort id
run         0
print "JKRFLOW_RESULT {' '.join(f'v{k} $(c_agg[{k}])' for k in range(1, nvec + 1))}"
print "JKRFLOW_RESULT {' '.join(f'a{k} $(c_agg[{k}][5])' for k in range(1, 11))}"
"""
    out = lammps.run(text, tmp_path, dict(px=nprocs, newton=newton), nprocs=nprocs)
    res = lammps.results(out)
    rows = np.loadtxt(tmp_path / "agg.dump", skiprows=9)
    return comps, res, rows


@pytest.mark.parametrize("nprocs,newton", [(1, "on"), (2, "on"), (2, "off")])
def test_constructed_agglomerates_are_exact(tmp_path, nprocs, newton):
    # newton off: a contact with a ghost is held by both ranks and must count once.
    comps, res, rows = run_scene(tmp_path, nprocs, newton)
    # Expected, from the construction: agglomerate ID = smallest atom ID of its members.
    tag, expect_id, expect_size, expect_dep = 1, [], [], []
    sizes, deposited, contacts = [], 0, 0
    for name, atoms, wall in comps:
        n = len(atoms)
        expect_id += [tag] * n
        expect_size += [n] * n
        expect_dep += [1 if wall else 0] * n
        tag += n
        if n >= 2:
            sizes.append(n)
            contacts += n if name == "ring" else n - 1
        deposited += n if wall else 0
    N = tag - 1
    assert rows[:, 0].tolist() == list(range(1, N + 1))
    assert rows[:, 1].tolist() == expect_id
    assert rows[:, 2].tolist() == expect_size
    assert rows[:, 3].tolist() == expect_dep
    # Exact global numbers (doubles of small integers and their ratios).
    assert res["v1"] == len(sizes)                       # 5 agglomerates
    assert res["v2"] == pytest.approx(sum(sizes) / N, rel=1e-12, abs=0)
    assert res["v3"] == pytest.approx(sum(sizes) / len(sizes), rel=1e-12, abs=0)
    assert res["v4"] == max(sizes)
    assert res["v5"] == pytest.approx(deposited / N, rel=1e-12, abs=0)
    assert res["v6"] == N
    assert res["v7"] == contacts
    assert res["v8"] == 1                                # the wall dimer
    hist = [0] * 10
    for name, atoms, _ in comps:
        hist[min(len(atoms), 10) - 1] += 1
    assert [res[f"v{8 + k}"] for k in range(1, 11)] == hist
    # Agglomerates are counted at their periodic-aware centre of mass: the chain across x = +-L
    # has its centre at x = L + 0.5 S (wrapped), not at the naive mean of wrapped positions.
    expect_bins = [0] * 10
    for _, atoms, _ in comps:
        if len(atoms) < 2:
            continue
        c = np.mean(np.array(atoms), axis=0)
        r = math.hypot(wrap(c[0]), wrap(c[1]))
        expect_bins[min(int(r / 1.5e-4 * 10), 9)] += 1
    assert [res[f"a{k}"] for k in range(1, 11)] == expect_bins
    # The centre is the wrapped one: x = -L + 0.5 S, r = hypot(L - 0.5 S, 5e-5) -> section 7.
    assert expect_bins[7] == 1


TENSION = HEAD + """
create_atoms 1 single ${x1} 0.0 0.0
create_atoms 1 single ${x2} 0.0 0.0
set         type 1 diameter {D}
set         type 1 density 2500
pair_style  jkr/rolling
pair_coeff  * * {MAT}
compute     agg all agglomerate
thermo_style custom step c_agg[1] c_agg[2]
run         0
print "JKRFLOW_RESULT touching_n $(c_agg[1]) touching_c $(c_agg[7])"
set         atom 2 x ${x3}
run         0
print "JKRFLOW_RESULT inside_n $(c_agg[1]) inside_c $(c_agg[7]) inside_single $(c_agg[9])"
set         atom 2 x ${x4}
run         0
print "JKRFLOW_RESULT beyond_n $(c_agg[1]) beyond_c $(c_agg[7]) beyond_single $(c_agg[9])"
""".replace("{D}", str(D)).replace("{MAT}", MATERIAL)


@pytest.mark.parametrize("nprocs", [1, 2])
def test_contact_in_tension_is_an_agglomerate_down_to_minus_deltaC(tmp_path, nprocs):
    # Two spheres straddling the rank boundary x = 0. Formed in contact, then pulled to
    # delta = -0.5 deltaC (JKR hysteresis holds the contact: one agglomerate) and to
    # delta = -1.01 deltaC (broken: two singles). deltaC from jkrflow.theory.jkr_scales.
    Estar = theory.effective_modulus(E, NU, E, NU)
    _, _, dC = theory.jkr_scales(D / 4, Estar, GAMMA)
    x1 = -S / 2
    res = lammps.results(lammps.run(TENSION, tmp_path, dict(px=nprocs, newton="on", x1=x1, x2=x1 + S, x3=x1 + D + 0.5 * dC,
                                                           x4=x1 + D + 1.01 * dC), nprocs=nprocs))
    assert (res["touching_n"], res["touching_c"]) == (1, 1)
    assert (res["inside_n"], res["inside_c"], res["inside_single"]) == (1, 1, 0)
    assert (res["beyond_n"], res["beyond_c"], res["beyond_single"]) == (0, 0, 2)


UNIFORM = lammps.preamble("0 4e-3 -1.1e-3 1.1e-3 -1.1e-3 1.1e-3", "p f f", processors="${px} 1 1") + """
region      pipe cylinder x 0.0 0.0 1e-3 0 4e-3
create_atoms 1 random ${n} 4242 pipe
set         type 1 diameter 1e-7
set         type 1 density 2500
neighbor    1e-6 bin
neigh_modify binsize 2e-4
atom_modify sort 1000 2e-4
pair_style  jkr/rolling
pair_coeff  * * E 1e8 nu 0.3 e 0.5 mu 0.3 gamma 0.0
compute     agg all agglomerate radial x 0.0 0.0 1e-3 10 norm ${norm}
thermo_style custom step c_agg[6] c_agg[1][1]
run         0
print "JKRFLOW_RESULT n $(c_agg[6]) {cols}"
"""


@pytest.mark.parametrize("nprocs,norm", [(1, "volume"), (2, "volume"), (1, "sections")])
def test_uniform_particles_give_flat_radial_profile(tmp_path, nprocs, norm):
    # 20 000 uniformly random points (create_atoms random, seed 4242) in a pipe of radius R: the
    # count of section k is binomial with p_k = (2k+1)/100, so C_r/C = n_k/(N p_k) (norm volume)
    # lies within 4 standard deviations sqrt((1-p_k)/(N p_k)) of 1 (7.0 % in the innermost
    # section, 0.9 % in the outermost). norm sections divides by the mean of the ten section
    # densities instead, which adds at most the same relative error again: bound 2x there.
    n = 20000
    cols = " ".join(f"c{k} $(c_agg[{k}][2]) n{k} $(c_agg[{k}][4]) m{k} $(c_agg[{k}][1])" for k in range(1, 11))
    res = lammps.results(lammps.run(UNIFORM.replace("{cols}", cols), tmp_path, dict(px=nprocs, n=n, norm=norm),
                                    nprocs=nprocs))
    assert res["n"] == n
    assert sum(res[f"n{k}"] for k in range(1, 11)) == n
    for k in range(10):
        p = (2 * k + 1) / 100
        bound = 4 * math.sqrt((1 - p) / (n * p)) * (1 if norm == "volume" else 2)
        assert res[f"c{k + 1}"] == pytest.approx(1.0, abs=bound), f"section {k}"
        assert res[f"m{k + 1}"] == pytest.approx((k + 0.5) / 10, rel=1e-12, abs=0)
        if norm == "volume":   # exact: the normalisation itself
            assert res[f"c{k + 1}"] == pytest.approx(res[f"n{k + 1}"] / (n * p), rel=1e-12, abs=0)
