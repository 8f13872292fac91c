"""The paper's figures (Haervig et al. 2018) from run files: the fraction of particles in
agglomerates (Figs. 10, 15), the average number of particles per agglomerate (Figs. 7, 8, 16) and
the radial number densities C_r/C per radial section (Figs. 5, 11-13, 17), as functions that
return a matplotlib Figure whose lines and bars hold exactly the values of the files, and the
command line that writes them (PNG) for one run folder, or several overlaid (a Stokes or Ad sweep):

    /usr/bin/python3 -m jkrflow.plot RUN [RUN ...] [-o OUT] [--label St_e] [--times 25 50 75 100]

RUN is a run's .h5 file or a folder holding one. Writes into OUT (default: the first RUN's folder)
fraction.png, mean_size.png, deposited.png and, when the runs have radial sections,
radial_agglomerates.png and radial_particles.png (one run: panels at --times; several runs: one
panel per run at the last of --times). Runs shorter than --times get panels at 1/4, 1/2, 3/4
and the end of the run.
"""
import argparse
import pathlib
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from jkrflow import h5  # noqa: E402

SERIES = {
    "fraction_in_agglomerates": "Fraction of particles in agglomerates",
    "mean_size": "Average number of particles per agglomerate",
    "fraction_deposited": "Fraction of particles deposited",
}
RADIAL_LABEL = {"C_agglomerates": "Agglomerate number density $C_r/C$",
                "C_particles": "Particle number density $C_r/C$"}
STYLES = ["-", "--", "-.", ":"]


def run_label(run, key=None):
    """'key = value' from the run's parameters when key is given and present, else its name."""
    if key and key in run.params:
        v = run.params[key]
        return f"{key} = {v:g}" if isinstance(v, float) else f"{key} = {v}"
    return run.name


def series(runs, key, labels=None, styles=None):
    """One line per run of the statistic `key` against t+ (or t). styles: per run a (colour, line
    style) pair (paired overlays, Figs. 7, 8); default: matplotlib's colours, a new style each 10."""
    fig, ax = plt.subplots(figsize=(5.5, 4.0))
    xlabel = None
    for n, run in enumerate(runs):
        t, xlabel = run.time_axis()
        color, ls = styles[n] if styles else (None, STYLES[(n // 10) % len(STYLES)])
        ax.plot(t, run.stats[key], ls, color=color, label=labels[n] if labels else run_label(run))
    ax.set_xlabel(xlabel)
    ax.set_ylabel(SERIES.get(key, key))
    ax.set_ylim(bottom=0)
    if len(runs) > 1:
        ax.legend(fontsize=8)
    fig.tight_layout()
    return fig


def nearest_records(run, times):
    """Indices of the records nearest to each of the given times (t+ when known, else s). When
    no times are given or some lie beyond the run: the records at 1/4, 1/2, 3/4 and all of it."""
    t, _ = run.time_axis()
    n = len(t)
    if not times or max(times) > t[-1] * (1 + 1e-9):
        return sorted({max(0, (n * k) // 4 - 1) for k in (1, 2, 3, 4)})
    return [int(np.argmin(np.abs(t - x))) for x in times]


def _bars(ax, run, which, record, title):
    edges = run.r_edges()
    ax.bar(edges[:-1], run.radial[which][record], width=np.diff(edges), align="edge",
           edgecolor="black", color="0.75")
    ax.axhline(1.0, color="black", lw=0.8, ls=":")
    ax.set_xlim(0, 1)
    ax.set_xlabel("$r/R$")
    ax.set_ylabel(RADIAL_LABEL[which])
    ax.set_title(title, fontsize=9)


def radial(run, which="C_agglomerates", times=(25, 50, 75, 100)):
    """C_r/C bars per radial section at the records nearest to `times` (Figs. 11-13; see
    nearest_records for runs that end earlier)."""
    records = nearest_records(run, list(times or []))
    t, _ = run.time_axis()
    unit = "$t^+$" if run.t_plus() is not None else "$t$"
    fig, axes = plt.subplots(1, len(records), figsize=(3.0 * len(records), 3.2), squeeze=False, sharey=True)
    for n, (ax, rec) in enumerate(zip(axes[0], records)):
        _bars(ax, run, which, rec, f"({chr(97 + n)}) {unit} = {t[rec]:.3g}")
    fig.tight_layout()
    return fig, records


def radial_runs(runs, which="C_agglomerates", time=None, labels=None):
    """C_r/C bars of several runs at one time, one panel per run (Figs. 5, 17)."""
    fig, axes = plt.subplots(1, len(runs), figsize=(3.0 * len(runs), 3.2), squeeze=False, sharey=True)
    records = []
    for n, (ax, run) in enumerate(zip(axes[0], runs)):
        rec = nearest_records(run, [] if time is None else [time])[-1]
        records.append(rec)
        label = labels[n] if labels else run_label(run)
        _bars(ax, run, which, rec, f"({chr(97 + n)}) {label}")
    fig.tight_layout()
    return fig, records


def velocity_profile(stats, label="LES", ref=None):
    """U+ against y+ with the viscous sub-layer and log law (Fig. 3) and, where pipe.stats measured
    it, u_x,rms+ in a second panel; ref (a jkrflow.pipe.dns.Profile): the DNS reference overlaid.
    stats: pipe.stats' dict."""
    from jkrflow import pipe
    rms = bool(stats.get("u_rms_plus"))
    fig, axes = plt.subplots(1, 2 if rms else 1, figsize=(8.4 if rms else 4.5, 3.4), squeeze=False)
    ax = axes[0][0]
    y = np.asarray(stats["y_plus"])
    ax.semilogx(y, stats["U_plus"], "-", color="C0", label=f"{label}, $Re_\\tau$ = {stats['re_tau']:.0f}")
    if ref is not None:
        sel = ref.y_plus > 0.5
        ax.semilogx(ref.y_plus[sel], ref.U_plus[sel], "--", color="C3", label=f"DNS, $Re_\\tau$ = {ref.re_tau:.0f}")
    yl = np.geomspace(1, max(y.max(), 30), 200)
    ax.semilogx(yl, pipe.stats.law_of_the_wall(yl), ":", color="black",
                label=f"$U^+ = y^+$; $\\ln(y^+)/{pipe.stats.KAPPA} + {pipe.stats.B}$")
    ax.set_xlabel("$y^+$")
    ax.set_ylabel("$U_x^+$")
    ax.legend(fontsize=7)
    if rms:
        b = axes[0][1]
        b.semilogx(y, stats["u_rms_plus"], "-", color="C0", label=label)
        if ref is not None:
            b.semilogx(ref.y_plus[sel], ref.u_rms_plus[sel], "--", color="C3", label="DNS")
        b.set_xlabel("$y^+$")
        b.set_ylabel("$u_{x,rms}^+$")
        b.legend(fontsize=7)
    if ref is not None:
        fig.text(0.01, 0.005, f"DNS: {ref.source}", fontsize=6, color="gray")
    fig.tight_layout(rect=(0, 0.03, 1, 1) if ref is not None else None)
    return fig


def autocorrelation(stats, D, U):
    """rho(s) of the centreline streamwise velocity against s U/D (Fig. 4), s0 and tau_L marked."""
    fig, ax = plt.subplots(figsize=(4.5, 3.4))
    s = np.asarray(stats["s"]) * U / D
    ax.plot(s, stats["rho"], "-", color="C0")
    ax.axhline(0, color="black", lw=0.8)
    ax.axvline(stats["s0"] * U / D, color="gray", ls="--", lw=0.8,
               label=f"$s_0$; $\\tau_L$ = {stats['tau_L_over_D_U']:.3f} $D/U$")
    ax.set_xlabel("$sU/D$")
    ax.set_ylabel("$\\rho(s)$")
    ax.legend(fontsize=8)
    fig.tight_layout()
    return fig


def pair_styles(runs, label_key, style_key):
    """A colour per value of label_key and a line style per value of style_key (Fig. 8: a colour
    per St_e, solid for lambda = 500 and dashed for 5000), and the labels that name both."""
    def value(r, k):
        return r.params.get(k)
    colours = {v: f"C{i % 10}" for i, v in enumerate(sorted({value(r, label_key) for r in runs}, key=str))}
    lines = {v: STYLES[i % len(STYLES)] for i, v in enumerate(sorted({value(r, style_key) for r in runs}, key=str))}
    styles = [(colours[value(r, label_key)], lines[value(r, style_key)]) for r in runs]
    labels = [f"{run_label(r, label_key)}, {run_label(r, style_key)}" for r in runs]
    return styles, labels


def write_figures(runs, out, label_key=None, times=(25, 50, 75, 100), style_key=None):
    """Writes the figures; returns the paths written. style_key: a paired overlay (pair_styles),
    of the time series only."""
    out = pathlib.Path(out)
    out.mkdir(parents=True, exist_ok=True)
    styles = None
    if style_key:
        styles, labels = pair_styles(runs, label_key, style_key)
    else:
        labels = [run_label(r, label_key) for r in runs]
    written = []

    def save(fig, name):
        path = out / name
        fig.savefig(path, dpi=120)
        plt.close(fig)
        written.append(path)

    for key, name in (("fraction_in_agglomerates", "fraction.png"), ("mean_size", "mean_size.png"),
                      ("fraction_deposited", "deposited.png")):
        save(series(runs, key, labels, styles), name)
    if all(r.radial for r in runs) and not style_key:
        for which, name in (("C_agglomerates", "radial_agglomerates.png"), ("C_particles", "radial_particles.png")):
            if len(runs) == 1:
                fig, _ = radial(runs[0], which, times)
            else:
                fig, _ = radial_runs(runs, which, times[-1] if times else None, labels)
            save(fig, name)
    return written


def main(argv=None):
    p = argparse.ArgumentParser(prog="python3 -m jkrflow.plot", description=__doc__.split("\n\n")[0])
    p.add_argument("runs", nargs="+", help="run .h5 files or folders holding one")
    p.add_argument("-o", "--out", help="output folder (default: the first run's folder)")
    p.add_argument("--label", help="parameter that labels each run, e.g. St_e or Ad")
    p.add_argument("--times", type=float, nargs="*", default=[25, 50, 75, 100],
                   help="times (t+ when the run gives U and D) of the radial panels")
    a = p.parse_args(argv)
    try:
        runs = [h5.load(r) for r in a.runs]
    except (OSError, KeyError) as e:
        print(f"jkrflow.plot: {e}", file=sys.stderr)
        return 1
    out = a.out or runs[0].path.parent
    for path in write_figures(runs, out, a.label, a.times):
        print(path)
    return 0


if __name__ == "__main__":
    sys.exit(main())
