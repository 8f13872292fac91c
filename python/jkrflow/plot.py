"""Command line: the paper's figures (PNG) for one run folder, or several overlaid (a Stokes or
Ad sweep).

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

from jkrflow import h5, plots


def write_figures(runs, out, label_key=None, times=(25, 50, 75, 100)):
    """Writes the figures; returns the paths written."""
    out = pathlib.Path(out)
    out.mkdir(parents=True, exist_ok=True)
    labels = [plots.run_label(r, label_key) for r in runs]
    written = []

    def save(fig, name):
        path = out / name
        fig.savefig(path, dpi=120)
        plots.plt.close(fig)
        written.append(path)

    for key, name in (("fraction_in_agglomerates", "fraction.png"), ("mean_size", "mean_size.png"),
                      ("fraction_deposited", "deposited.png")):
        save(plots.series(runs, key, labels), name)
    if all(r.radial for r in runs):
        for which, name in (("C_agglomerates", "radial_agglomerates.png"), ("C_particles", "radial_particles.png")):
            if len(runs) == 1:
                fig, _ = plots.radial(runs[0], which, times)
            else:
                fig, _ = plots.radial_runs(runs, which, times[-1] if times else None, labels)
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
