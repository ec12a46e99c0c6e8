"""Measurements of the GLR residual test (``diagnosis: {kind: glr}``) for docs/fdi.md.

``PYTHONPATH=. python3 docs/fdi/glr_study.py [--only PART] [--seeds N] [--config plain|robust]
[--mismatch SET]`` (from a checkout: a script run by its path imports the checkout's code only
with ``PYTHONPATH``) flies ``scenarios/fdi/glr/rudder-loss.yaml`` (exact plant, the fdi
sensors' noise, 30 s, the filter designed for moderate air) and prints:

1. *Kinds*: each fault at 10 s (moderate air; the floating rudder and the hard-overs also in
   still air, hard-overs flown 14 s since the aircraft departs), its declarations.
2. *False alarms*: fault-free flights, ``--seeds`` turbulence/noise seeds per plant air (light,
   moderate, severe) and per shipped mismatch set (moderate air). At the stated 0.01 per hour a
   declaration is a false alarm; the 95 % upper confidence limit on the rate is Poisson's
   (Garwood: χ²₀.₉₅(2n + 2) / 2T). The recorded alarm level gives every stated rate λ at once:
   the evaluations (every 0.25 s) at which a test would have fired at λ, against the union
   bound's λ T.
3. *Floating*: the floating rudder in moderate air over ``--seeds`` seeds.
4. *Limits*: smaller losses (nominal plant), and fault-free flights with the lateral derivatives
   ×0.5 and ×1.6, beyond a stated ±30 %.

``--config robust`` adds the diagnoser's stated model uncertainty (:data:`ROBUST`: the
derivative fractions its threshold allows for, the control derivatives' among them, and bias
states for the trim's constant force and moments); ``plain`` (the default) is the scenario's.

Every run is one process after the other (one core).
"""

from __future__ import annotations

import argparse
import copy
from pathlib import Path

import numpy as np
import scipy.stats
import yaml

from ftcsim.harness.loop.runner import run_scenario
from ftcsim.harness.scenario import parse_scenario

BASE = Path(__file__).resolve().parents[2] / "scenarios" / "fdi" / "glr" / "rudder-loss.yaml"
LATERAL = ("CY_beta", "Cl_beta", "Cl_p", "Cl_r", "Cn_beta", "Cn_p", "Cn_r")
LONGITUDINAL = ("CL_alpha", "Cm_alpha", "Cm_alphadot", "Cm_q", "CD_alpha")
MISMATCH = {
    "lateral -30 %": {"derivatives": {k: {"scale": 0.7} for k in LATERAL}},
    "lateral +30 %": {"derivatives": {k: {"scale": 1.3} for k in LATERAL}},
    "longitudinal -20 %": {"derivatives": {k: {"scale": 0.8} for k in LONGITUDINAL}},
    "longitudinal +20 %": {"derivatives": {k: {"scale": 1.2} for k in LONGITUDINAL}},
    "mass +15 %": {"mass": {"mass_scale": 1.15, "Ixx_scale": 1.15, "Iyy_scale": 1.15,
                            "Izz_scale": 1.15, "Ixz_scale": 1.15}},
    "c.g. 0.10 MAC aft": {"mass": {"cg_shift_mac": 0.10}},
}  # fmt: skip
STILL = {"mismatch": {"turbulence": None}}
#: The robust diagnoser: what it states of its own model (never the plant's mismatch).
ROBUST = {
    "diagnosis": {
        "model_uncertainty": {"lateral": 0.3, "longitudinal": 0.35, "control": 0.15},
        "bias_sigma": {"U_fps2": 0.5, "W_fps2": 5.0, "Q_radps2": 0.2},
        "bias_tau_s": 600.0,
    }
}
CONFIGS = {"plain": {}, "robust": ROBUST}
KINDS = {
    "rudder loss": ({"surface": "rudder", "kind": "loss", "eta": 0.0}, {}),
    "aileron η = 0.5": ({"surface": "aileron", "kind": "loss", "eta": 0.5}, {}),
    "aileron loss": ({"surface": "aileron", "kind": "loss", "eta": 0.0}, {}),
    "rudder stuck 0.05 rad": ({"surface": "rudder", "kind": "stuck", "position_rad": 0.05}, {}),
    "rudder floating": ({"surface": "rudder", "kind": "floating"}, {}),
    "rudder floating, still air": ({"surface": "rudder", "kind": "floating"}, STILL),
    "elevator hard-over +": (
        {"surface": "elevator", "kind": "hardover", "direction": 1},
        {"duration_s": 14.0},
    ),
    "rudder hard-over −, still air": (
        {"surface": "rudder", "kind": "hardover", "direction": -1},
        {"duration_s": 14.0, **STILL},
    ),
    "rudder loss, no doublet": (
        {"surface": "rudder", "kind": "loss", "eta": 0.0},
        {"reference": {"kind": "constant"}},
    ),
}
RATES_PER_H = (0.01, 1.0, 100.0, 3600.0)


def _merge(base: dict, over: dict) -> dict:
    out = copy.deepcopy(base)
    for k, v in over.items():
        if isinstance(v, dict) and isinstance(out.get(k), dict):
            out[k] = _merge(out[k], v)
        else:
            out[k] = copy.deepcopy(v)
    return out


def fly(over: dict, config: str = "plain"):
    """One run of the base scenario with ``over`` merged in: (scenario, result, declarations)."""
    raw = _merge(_merge(yaml.safe_load(BASE.read_text()), CONFIGS[config]), over)
    raw["mismatch"] = {k: v for k, v in raw["mismatch"].items() if v is not None}
    sc = parse_scenario(raw)
    res = run_scenario(sc, progress=False)
    decl = [e for e in res.events if e["kind"] == "diagnosis_declared"]
    return sc, res, decl


def _levels(sc, res) -> np.ndarray:
    cols = res.recorder.columns()
    stride = round(sc.diagnosis.stride_s * sc.controller.rate_hz)
    level = np.min([cols[f"alarm_rate_{s}_per_h"] for s in ("de", "da", "dr")], axis=0)
    t = cols["t_s"][stride::stride]
    return level[stride::stride][t >= sc.diagnosis.warmup_s]


def kinds(config: str, mismatch: str | None = None) -> None:
    """The table of each fault kind's declarations (on a mismatch set's plant if named).

    The delay is from the fault to the first declaration of its surface and kind after it.
    """
    print(
        "| fault (at 10 s) | status | delay to the right declaration (s) "
        "| declarations: time (s), surface, kind, η or δ (rad) |"
    )
    print("|---|---|---|---|")
    mm = {} if mismatch is None else {"mismatch": MISMATCH[mismatch]}
    for name, (fault, over) in KINDS.items():
        _, res, decl = fly(_merge(mm, {"faults": [{**fault, "time_s": 10.0}], **over}), config)
        text = "; ".join(
            f"{e['time_s']:.2f} {e['surface']} {e['fault']} "
            + (f"η {e['eta']:.2f}" if e["position_rad"] is None else f"{e['position_rad']:+.3f}")
            for e in decl
        )
        right = [
            e["time_s"] - 10.0
            for e in decl
            if e["surface"] == fault["surface"]
            and e["fault"] == fault["kind"]
            and e["time_s"] > 10.0
        ]
        delay = f"{right[0]:.2f}" if right else "missed"
        print(f"| {name} | {res.status} | {delay} | {text or '—'} |", flush=True)


def _listed(decl) -> str:
    return "; ".join(f"{e['time_s']:.2f} {e['surface']} {e['fault']}" for e in decl) or "—"


def floating(seeds: int, config: str) -> None:
    """The floating rudder in moderate air over turbulence seeds: its declarations."""
    print("| seed | status | declarations: time (s), surface, kind |")
    print("|---|---|---|")
    for seed in range(1, seeds + 1):
        over = {"faults": [{"surface": "rudder", "kind": "floating", "time_s": 10.0}],
                "mismatch": {"seed": seed}}  # fmt: skip
        _, res, decl = fly(over, config)
        print(f"| {seed} | {res.status} | {_listed(decl)} |", flush=True)


def limits(config: str) -> None:
    """Smaller losses at 10 s (nominal plant), and fault-free flights beyond ±30 % lateral."""
    print("| case | status | delay to the right declaration (s) | declarations |")
    print("|---|---|---|---|")
    for surf, eta in (("rudder", 0.5), ("rudder", 0.25), ("aileron", 0.25), ("elevator", 0.5)):
        fault = {"surface": surf, "kind": "loss", "eta": eta, "time_s": 10.0}
        _, res, decl = fly({"faults": [fault]}, config)
        right = [e["time_s"] - 10.0 for e in decl if e["surface"] == surf and e["time_s"] > 10.0]
        delay = f"{right[0]:.2f}" if right else "missed"
        print(f"| {surf} η = {eta} | {res.status} | {delay} | {_listed(decl)} |", flush=True)
    for scale in (0.5, 1.6):
        for seed in (1, 2):
            mm = {"derivatives": {k: {"scale": scale} for k in LATERAL}, "seed": seed}
            _, res, decl = fly({"faults": [], "mismatch": mm}, config)
            name = f"lateral ×{scale}, fault-free, seed {seed}"
            print(f"| {name} | {res.status} | — | {_listed(decl)} |", flush=True)


def false_alarms(seeds: int, config: str) -> None:
    """The table of fault-free flights: declarations, their bound, alarms at every rate."""
    cells = [(f"{sev} air", {"mismatch": {"turbulence": {"severity": sev}}}) for sev in
             ("light", "moderate", "severe")]  # fmt: skip
    cells += [(f"{name}, moderate air", {"mismatch": mm}) for name, mm in MISMATCH.items()]
    head = " | ".join(f"λ = {r:g}/h: evaluations (bound λT)" for r in RATES_PER_H[1:])
    print(f"| plant | runs | flown (h) | declared at 0.01/h | 95 % UCL (per h) | {head} |")
    print("|---|---|---|---|---|" + "---|" * (len(RATES_PER_H) - 1))
    for name, over in cells:
        n_decl, flown_h, levels = 0, 0.0, []
        first = []
        for seed in range(1, seeds + 1):
            sc, res, decl = fly(_merge({"faults": [], "mismatch": {"seed": seed}}, over), config)
            n_decl += len(decl)
            if decl:
                first.append(f"{decl[0]['time_s']:.1f} s {decl[0]['surface']} {decl[0]['fault']}")
            flown_h += (sc.duration_s - sc.diagnosis.warmup_s) / 3600.0
            levels.append(_levels(sc, res))
        lv = np.concatenate(levels)
        ucl = scipy.stats.chi2.ppf(0.95, 2 * n_decl + 2) / 2.0 / flown_h
        counts = " | ".join(f"{int(np.sum(lv < r))} ({r * flown_h:.3g})" for r in RATES_PER_H[1:])
        extra = f" (first: {', '.join(first)})" if first else ""
        print(
            f"| {name} | {seeds} | {flown_h:.4f} | {n_decl}{extra} | {ucl:.0f} | {counts} |",
            flush=True,
        )


def main() -> None:
    """Print the tables (``--only`` one of them)."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=4)
    ap.add_argument("--only", choices=("kinds", "false-alarms", "floating", "limits"))
    ap.add_argument("--config", choices=tuple(CONFIGS), default="plain")
    ap.add_argument("--mismatch", choices=tuple(MISMATCH), help="kinds on this plant")
    args = ap.parse_args()
    if args.only in (None, "kinds"):
        kinds(args.config, args.mismatch)
    if args.only in (None, "false-alarms"):
        false_alarms(args.seeds, args.config)
    if args.only in (None, "floating"):
        floating(args.seeds, args.config)
    if args.only in (None, "limits"):
        limits(args.config)


if __name__ == "__main__":
    main()
