"""Pipe-flow DNS reference profiles, and the fidelity of an LES measured against them.

The data: El Khoury et al. (2013), Flow Turbul. Combust. 91:475, Re_tau = 181, 361 and 550 at
Re_b = 5 300, 11 700 and 19 000 (the KTH files, CC BY 4.0, in jkrflow/data/pipe_dns; see its README).
The paper we reproduce runs Re_b = 10 000, between the first two cases, so `at_bulk_reynolds`
interpolates between the two cases that bracket Re_b:
- Re_tau: log-linear in Re_b (the two cases give Re_tau ~ Re_b^0.872, Blasius' 7/8);
- the profiles: with the weight w = ln(Re_tau/Re_lo)/ln(Re_hi/Re_lo) (U_c+ grows as ln Re_tau,
  the log law's way), each case read at y_k+ = y+ (Re_k/Re_tau)^(y+/Re_tau): the same y+ near
  the wall (inner scaling), the same y/R at the centre (outer scaling).

    /usr/bin/python3 -m jkrflow.pipe.dns [RE_B]   (prints the reference's Re_tau, U_c/U_b, u_rms+ peak)
"""
import argparse
import dataclasses
import functools
import math
import pathlib
import re

import numpy as np

DATA = pathlib.Path(__file__).parents[1] / "data" / "pipe_dns"
CASES = ("180", "360", "550")
SOURCE = "El Khoury et al. (2013) pipe DNS"
LOG_BAND = (30.0, 0.3)     # the log region: 30 < y+ < 0.3 Re_tau
WIDE_BAND = (5.0, 0.8)     # the profile from the buffer layer out: 5 < y+ < 0.8 Re_tau


@dataclasses.dataclass(frozen=True)
class Profile:
    """A mean profile in wall units, from the wall (y+ = 0) to the centreline (y+ = Re_tau)."""
    re_b: float
    re_tau: float
    y_plus: np.ndarray
    U_plus: np.ndarray
    u_rms_plus: np.ndarray      # the streamwise rms, u_z,rms+
    source: str

    def U(self, y_plus):
        return np.interp(y_plus, self.y_plus, self.U_plus)

    def u_rms(self, y_plus):
        return np.interp(y_plus, self.y_plus, self.u_rms_plus)

    def u_rms_peak(self):
        """(peak u_rms+, its y+): the grid maximum refined by a parabola through its neighbours."""
        k = int(np.argmax(self.u_rms_plus))
        if not 0 < k < len(self.y_plus) - 1:   # at an end: no neighbours to refine with
            return float(self.u_rms_plus[k]), float(self.y_plus[k])
        y, u = self.y_plus[k - 1:k + 2], self.u_rms_plus[k - 1:k + 2]
        a, b, c = np.polyfit(y, u, 2)
        return float(c - b * b / (4 * a)), float(-b / (2 * a))

    def U_centre_over_U_bulk(self):
        return float(self.U_plus[-1] * 2 * self.re_tau / self.re_b)   # u_tau/U_b = 2 Re_tau/Re_b


@functools.lru_cache(maxsize=None)
def load(case):
    """One DNS case ('180', '360' or '550') as a Profile; its Re_b and Re_tau from the header."""
    if case not in CASES:
        raise ValueError(f"pipe.dns: no case '{case}' (cases: {', '.join(CASES)})")
    path = DATA / f"{case}_Re_1.dat"
    text = path.read_text()
    re_b = float(re.search(r"Re_b\s*=\s*([0-9.eE+]+)", text).group(1))
    re_tau = float(re.search(r"^%?\s*Re_tau\s*=\s*([-0-9.eE+]+)", text, re.M).group(1))
    rows = [line.split() for line in text.splitlines() if line.strip() and line.lstrip()[0] in "0123456789.-+"]
    d = np.array(rows, dtype=float)[::-1]    # from the wall to the centre
    d.flags.writeable = False                # cached and shared: read-only
    return Profile(re_b, re_tau, d[:, 1], d[:, 2], d[:, 6], f"{SOURCE}, Re_tau = {re_tau:.0f}")


def at_bulk_reynolds(re_b, n=600, cases=CASES):
    """The reference Profile at bulk Reynolds number re_b, interpolated between the two of `cases`
    that bracket it (see the module's docstring); ValueError outside the cases' range."""
    cases = sorted((load(c) for c in cases), key=lambda p: p.re_b)
    if not cases[0].re_b <= re_b <= cases[-1].re_b:
        raise ValueError(f"pipe.dns: Re_b = {re_b:g} lies outside the DNS cases' range "
                         f"{cases[0].re_b:g} .. {cases[-1].re_b:g}")
    k = min(int(np.searchsorted([p.re_b for p in cases], re_b, side="right")) - 1, len(cases) - 2)
    lo, hi = cases[k], cases[k + 1]
    s = math.log(re_b / lo.re_b) / math.log(hi.re_b / lo.re_b)
    re_tau = lo.re_tau * (hi.re_tau / lo.re_tau) ** s
    w = math.log(re_tau / lo.re_tau) / math.log(hi.re_tau / lo.re_tau)
    y = np.concatenate([[0.0], np.geomspace(0.05, re_tau, n)])
    eta = y / re_tau

    def read(p, field):
        return np.interp(y * (p.re_tau / re_tau) ** eta, p.y_plus, field)

    U = (1 - w) * read(lo, lo.U_plus) + w * read(hi, hi.U_plus)
    u = (1 - w) * read(lo, lo.u_rms_plus) + w * read(hi, hi.u_rms_plus)
    return Profile(re_b, re_tau, y, U, u, f"{SOURCE}, interpolated to Re_b = {re_b:g} "
                   f"(Re_tau = {re_tau:.0f}) between Re_tau = {lo.re_tau:.0f} and {hi.re_tau:.0f}")


def _band_errors(y, u, ref, re_tau, band):
    lo, frac = band
    sel = (y > lo) & (y < frac * re_tau) & (y <= ref.y_plus[-1])
    if not sel.any():
        return float("nan"), float("nan")
    rel = np.abs(u[sel] / ref.U(y[sel]) - 1)
    return float(rel.max()), float(rel.mean())


def fidelity(y_plus, U_plus, re_tau, ref, u_rms_plus=None, U_centre_over_U_bulk=None):
    """An LES profile (in its own wall units) against the reference Profile `ref`: a dict of
    Re_tau's error, the largest relative U+ error over the log band (30 < y+ < 0.3 Re_tau), the
    largest and the mean over the wide band (5 < y+ < 0.8 Re_tau; only where ref has data), the
    peak u_rms+ and its y+ against ref's, and U_c/U_b against ref's."""
    y, u = np.asarray(y_plus, dtype=float), np.asarray(U_plus, dtype=float)
    log_max, log_mean = _band_errors(y, u, ref, re_tau, LOG_BAND)
    wide_max, wide_mean = _band_errors(y, u, ref, re_tau, WIDE_BAND)
    peak, peak_y = ref.u_rms_peak()
    out = {"source": ref.source, "ref_re_tau": ref.re_tau, "re_tau_rel_error": re_tau / ref.re_tau - 1,
           "U_plus_log_band_max_rel_error": log_max, "U_plus_log_band_mean_rel_error": log_mean,
           "U_plus_max_rel_error": wide_max, "U_plus_mean_rel_error": wide_mean,
           "ref_u_rms_plus_peak": peak, "ref_u_rms_plus_peak_y_plus": peak_y,
           "ref_U_centre_over_U_bulk": ref.U_centre_over_U_bulk()}
    if u_rms_plus is not None and len(u_rms_plus):
        r = np.asarray(u_rms_plus, dtype=float)
        k = int(np.argmax(r))
        out.update(u_rms_plus_peak=float(r[k]), u_rms_plus_peak_y_plus=float(y[k]),
                   u_rms_plus_peak_rel_error=float(r[k] / peak - 1))
    if U_centre_over_U_bulk is not None:
        out["U_centre_over_U_bulk_rel_error"] = U_centre_over_U_bulk / out["ref_U_centre_over_U_bulk"] - 1
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(prog="jkrflow.pipe.dns", description=__doc__.split("\n\n")[0])
    ap.add_argument("re_b", nargs="?", type=float, default=1e4, help="bulk Reynolds number (default 10 000)")
    a = ap.parse_args(argv)
    try:
        ref = at_bulk_reynolds(a.re_b)
    except ValueError as err:
        raise SystemExit(str(err))
    peak, y = ref.u_rms_peak()
    print(f"{ref.source}: Re_tau = {ref.re_tau:.1f}, U_c+ = {ref.U_plus[-1]:.2f}, "
          f"U_c/U_b = {ref.U_centre_over_U_bulk():.3f}, peak u_z,rms+ = {peak:.3f} at y+ = {y:.1f}")


if __name__ == "__main__":
    main()
