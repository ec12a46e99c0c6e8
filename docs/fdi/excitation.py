"""Active excitation (``diagnosis.excitation``): detection delay against its cost, for docs/fdi.md.

``python3 docs/fdi/excitation.py [--seeds N]`` flies the GLR ROC campaigns' base
(scenarios/campaigns/base/glr-quiet.yaml: exact plant, no manoeuvre, fault at 10 s, 25 s, the test
set for 0.001 per hour) with and without the excitation (its defaults), on the same turbulence and
noise seeds 1..N (``--trigger R`` sets ``trigger_alarms_per_hour``, ``--cases`` picks cases), and
prints per case:

- the first declaration's delay after the fault (at the run's stated rate) and on which surface;
- the doublets flown per run;
- the cost J from the fault on (``post_fault.cost_J``; a fault-free case carries a no-op loss,
  η = 1 at 10 s, so that J is taken over the same span);
- passenger comfort at the c.g. over t ≥ 10 s: the normal and lateral load factor increments
  Δn_z = n_z − 1 and n_y, from the plant's own specific force at the c.g. at each control
  sample (:meth:`~ftcsim.harness.plants.base.Plant.accelerations`, what its accelerometers
  read before any instrument: n_y = f_y/g, n_z = −f_z/g), their peak |·| and RMS with and
  without the excitation, and the peak and RMS of the difference between the two runs on the
  same seed (the excitation's own increment, the accommodation's change included).

``--figure`` instead draws ``excitation.png`` beside this script: the slow case (aileron lost,
light air, seed 1) with and without the excitation — the aileron's alarm level against the
trigger and the stated rate, the aileron command, and the load factors at the c.g.

Every run is one process after the other (one core).
"""

from __future__ import annotations

import argparse
import copy
from pathlib import Path

import numpy as np
import yaml

from ftcsim.harness.evaluate.metrics import compute_metrics
from ftcsim.harness.loop.runner import run_scenario
from ftcsim.harness.plants.native import NativePlant
from ftcsim.harness.scenario import parse_scenario

ROOT = Path(__file__).resolve().parents[2]
BASE = ROOT / "scenarios" / "campaigns" / "base" / "glr-quiet.yaml"
T_FAULT_S = 10.0
NO_FAULT = {"surface": "rudder", "kind": "loss", "eta": 1.0, "time_s": T_FAULT_S}
CASES: dict[str, tuple[dict, str]] = {
    "aileron loss, light air": (
        {"surface": "aileron", "kind": "loss", "eta": 0.0, "time_s": T_FAULT_S},
        "light",
    ),
    "aileron η = 0.5, light air": (
        {"surface": "aileron", "kind": "loss", "eta": 0.5, "time_s": T_FAULT_S},
        "light",
    ),
    "rudder loss, light air": (
        {"surface": "rudder", "kind": "loss", "eta": 0.0, "time_s": T_FAULT_S},
        "light",
    ),
    "fault-free, light air": (NO_FAULT, "light"),
    "fault-free, moderate air": (NO_FAULT, "moderate"),
}


def fly(fault: dict, severity: str, seed: int, excite: bool, excitation: dict | None = None):
    """One run of the base: (result, metrics, [f_x, f_y, f_z, g] at each control sample)."""
    raw = yaml.safe_load(BASE.read_text())
    raw = copy.deepcopy(raw)
    raw["faults"] = [dict(fault)]
    raw["mismatch"]["turbulence"] = {"severity": severity}
    raw["mismatch"]["seed"] = seed
    if excite:
        raw["diagnosis"]["excitation"] = dict(excitation or {})
    seen: list[list[float]] = []
    sample = NativePlant.sample

    def sample_and_feel(self):  # the plant's specific force at each control sample
        seen.append([*self.accelerations()[:3], self._aircraft.g_fps2])
        return sample(self)

    NativePlant.sample = sample_and_feel  # type: ignore[method-assign]
    try:
        res = run_scenario(parse_scenario(raw), progress=False)
    finally:
        NativePlant.sample = sample  # type: ignore[method-assign]
    return res, compute_metrics(res), np.array(seen)


def comfort(res, felt: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(t, Δn_z, n_y) at the c.g. at each recorded sample (the plant's specific force)."""
    t = res.recorder.columns()["t_s"]
    f = felt[: len(t)]
    g = f[:, 3]
    return t, -f[:, 2] / g - 1.0, f[:, 1] / g


def _rms(x: np.ndarray) -> float:
    return float(np.sqrt(np.mean(x**2)))


def _delay(res) -> tuple[float | None, str]:
    decl = [e for e in res.events if e["kind"] == "diagnosis_declared"]
    if not decl:
        return None, "—"
    return decl[0]["time_s"] - T_FAULT_S, f"{decl[0]['surface']} {decl[0]['fault']}"


def _fmt(xs: list[float | None], n: int) -> str:
    got = [x for x in xs if x is not None]
    if not got:
        return f"0/{n}"
    return f"{len(got)}/{n}: {np.mean(got):.2f} [{min(got):.2f}, {max(got):.2f}]"


def figure(out: Path) -> None:
    """The slow case, seed 1, with and without the excitation (``excitation.png``)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fault, severity = CASES["aileron loss, light air"]
    fig, axes = plt.subplots(3, 1, figsize=(9, 9), sharex=True)
    stated = yaml.safe_load(BASE.read_text())["diagnosis"]["false_alarms_per_hour"]
    for excite, colour in ((False, "tab:gray"), (True, "tab:blue")):
        res, _, felt = fly(fault, severity, 1, excite)
        cols = res.recorder.columns()
        t = cols["t_s"]
        label = "with excitation" if excite else "without"
        level = np.where(
            np.isfinite(cols["alarm_rate_da_per_h"]), cols["alarm_rate_da_per_h"], np.nan
        )
        axes[0].semilogy(t, np.maximum(level, 1e-6), color=colour, label=f"aileron level, {label}")
        axes[1].plot(t, cols["da_cmd_rad"], color=colour, label=f"aileron command, {label}")
        _, nz, ny = comfort(res, felt)
        if excite:
            axes[2].plot(t, ny, color="tab:blue", label="n_y, with excitation")
            axes[2].plot(t, nz, color="tab:orange", lw=0.8, label="n_z − 1, with excitation")
        for e in res.events:
            if e["kind"] == "excitation" and excite:
                for ax in axes:
                    ax.axvline(e["time_s"], color="tab:blue", ls=":", lw=1)
            if e["kind"] == "diagnosis_declared":
                for ax in axes:
                    ax.axvline(e["time_s"], color=colour, ls="--", lw=1)
    axes[0].axhline(1000.0, color="tab:red", lw=1, label="trigger, 1000 per hour")
    axes[0].axhline(stated, color="k", lw=1, label=f"stated rate, {stated:g} per hour")
    axes[0].set_ylabel("alarm level (per flight hour)")
    axes[0].set_ylim(1e-6, 1e6)
    axes[1].set_ylabel("aileron command (rad)")
    axes[2].set_ylabel("load factor at the c.g. (g)")
    axes[2].set_xlabel("time (s); fault at 10 s; dotted: doublets begin, dashed: declarations")
    for ax in axes:
        ax.axvline(T_FAULT_S, color="tab:red", lw=1.5)
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8, loc="upper left")
    fig.suptitle(
        "Active excitation on the slow case: aileron lost at 10 s, light air, no manoeuvre (seed 1)"
    )
    fig.tight_layout()
    fig.savefig(out / "excitation.png", dpi=110)
    plt.close(fig)


def main() -> None:
    """Print the table (markdown), or draw the figure (``--figure``)."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=4)
    ap.add_argument("--trigger", type=float, help="trigger_alarms_per_hour (default: the field's)")
    ap.add_argument("--cases", nargs="*", choices=list(CASES), help="only these cases")
    ap.add_argument("--figure", action="store_true", help="draw excitation.png instead")
    args = ap.parse_args()
    if args.figure:
        figure(Path(__file__).resolve().parent)
        return
    excitation = {} if args.trigger is None else {"trigger_alarms_per_hour": args.trigger}
    seeds = range(1, args.seeds + 1)
    print(
        "| case | excitation | declared: delay (s), mean [min, max] | first declared | "
        "doublets per run | J (mean) | peak / RMS |Δn_z| (g) | peak / RMS |n_y| (g) | "
        "on − off: peak / RMS Δn_z (g) | on − off: peak / RMS n_y (g) |"
    )
    print("|---|---|---|---|---|---|---|---|---|---|")
    flown: list[str] = []
    for name, (fault, severity) in CASES.items():
        if args.cases and name not in args.cases:
            continue
        rows: dict[bool, dict] = {}
        series: dict[bool, list] = {False: [], True: []}
        for excite in (False, True):
            delays, kinds, doublets, J = [], [], [], []
            nz_pk, nz_rms, ny_pk, ny_rms = [], [], [], []
            for seed in seeds:
                res, m, felt = fly(fault, severity, seed, excite, excitation)
                d, k = _delay(res)
                delays.append(d)
                kinds.append(k)
                started = [e for e in res.events if e["kind"] == "excitation"]
                doublets.append(len(started))
                decl = [e for e in res.events if e["kind"] == "diagnosis_declared"]
                said = (
                    f"{decl[0]['time_s']:.2f} s {decl[0]['surface']} {decl[0]['fault']}"
                    if decl
                    else "none"
                )
                flown.append(f"- {name}, {'on' if excite else 'off'}, seed {seed}: declared {said}")
                if excite:
                    flown[-1] += "; doublets " + (
                        ", ".join(
                            f"{e['time_s']:.2f} s {e['surface']} ({e['alarm_rate_per_h']:.0f}/h)"
                            for e in started
                        )
                        or "none"
                    )
                J.append(m["post_fault"]["cost_J"])
                t, nz, ny = comfort(res, felt)
                w = t >= T_FAULT_S
                series[excite].append((nz[w], ny[w]))
                nz_pk.append(np.max(np.abs(nz[w])))
                nz_rms.append(_rms(nz[w]))
                ny_pk.append(np.max(np.abs(ny[w])))
                ny_rms.append(_rms(ny[w]))
            rows[excite] = {
                "delay": _fmt(delays, len(seeds)),
                "kinds": ", ".join(sorted(set(kinds))),
                "doublets": f"{np.mean(doublets):.2f}",
                "J": f"{np.mean(J):.3g}",
                "nz": f"{np.max(nz_pk):.4f} / {np.mean(nz_rms):.4f}",
                "ny": f"{np.max(ny_pk):.4f} / {np.mean(ny_rms):.4f}",
            }
        dz = [a[0] - b[0] for a, b in zip(series[True], series[False], strict=True)]
        dy = [a[1] - b[1] for a, b in zip(series[True], series[False], strict=True)]
        diff_z = f"{max(np.max(np.abs(x)) for x in dz):.4f} / {np.mean([_rms(x) for x in dz]):.4f}"
        diff_y = f"{max(np.max(np.abs(x)) for x in dy):.4f} / {np.mean([_rms(x) for x in dy]):.4f}"
        for excite in (False, True):
            r = rows[excite]
            tail = f"{diff_z} | {diff_y}" if excite else "| "
            print(
                f"| {name if not excite else ''} | {'on' if excite else 'off'} | {r['delay']} | "
                f"{r['kinds']} | {r['doublets']} | {r['J']} | {r['nz']} | {r['ny']} | {tail} |",
                flush=True,
            )
    print("\nPer run: the first declaration; doublets (time, surface, the level that began it):\n")
    print("\n".join(flown))


if __name__ == "__main__":
    main()
