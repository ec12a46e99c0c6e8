"""ROC and delay curves of the GLR test from the campaigns' records, for docs/fdi.md.

``python3 docs/fdi/roc.py RESULTS`` reads the records of the campaigns run into ``RESULTS/<name>``
(``ftcsim campaign scenarios/campaigns/<name>.yaml --out RESULTS/<name>``: glr-roc,
glr-false-alarms, glr-roc-kinds, glr-roc-mismatch, glr-npa-vs-assumed, and the robust
configuration's glr-roc-mismatch-robust, glr-false-alarms-robust, glr-false-alarms-mismatch and
glr-false-alarms-mismatch-robust; over hours, glr-false-alarms-long and
glr-false-alarms-mismatch-robust-long; glr-roc-robust and glr-roc-kinds-robust), prints the tables
of docs/fdi.md and writes the figures ``roc-loss.png``, ``false-alarms.png``, ``roc-kinds.png``,
``roc-mismatch.png``, plain beside robust ``roc-mismatch-robust.png`` and
``false-alarms-robust.png``, ``false-alarms-long.png``, and ``roc-loss-robust.png`` and
``roc-kinds-robust.png``, beside this script (or into ``--figures DIR``). Each figure is drawn
only from the campaigns present.

Everything is read from each run's ``roc`` section (metrics.json: its first alarm at each stated
rate λ, from the recorded alarm level; no run is flown again):

- *detection probability* at λ: the fraction of faulty runs whose first alarm at λ came after
  the fault (a run whose first alarm came before it is a false alarm, not a detection);
- *delay* at λ: that alarm's time after the fault (the declaration follows after the 0.5 s
  isolation, when it confirms);
- *false-alarm rate* at λ: false first alarms per hour of fault-free flight watched (the time
  from the warm-up to the first alarm or the fault). Runs that share a seed and an air share
  their flight until the fault (common random numbers), so each (arm, air, seed) is counted
  once, from its fault-free run. With n alarms in T hours the 95 % upper limit is Garwood's
  χ²₀.₉₅(2n + 2)/2T.

The NPA comparison (glr-npa-vs-assumed) is paired run for run: pass rates, the cost J, and an
exact McNemar test on the discordant pairs (two-sided binomial test with p = 1/2) and a sign test
on J.
"""

from __future__ import annotations

import argparse
import json
from collections import defaultdict
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
import scipy.stats

from ftcsim.harness.evaluate.results import ROC_RATES_PER_H, roc_rate_key

HERE = Path(__file__).resolve().parent
SEVERITIES = ("light", "moderate", "severe")
SURFACES = ("elevator", "aileron", "rudder")
COLOURS = {"light": "tab:green", "moderate": "tab:orange", "severe": "tab:red"}
STYLES = {"elevator": "-", "aileron": "--", "rudder": ":"}
MARKERS = {"elevator": "s", "aileron": "o", "rudder": "^"}


def records(folder: Path) -> list[dict]:
    """The campaign's run records (each with its arm: ``law``, "" for the base)."""
    out = []
    for p in sorted((folder / "records").glob("*.json")):
        r = json.loads(p.read_text())
        r.setdefault("law", "")
        r["campaign"] = folder.name
        out.append(r)
    return out


def _rate(r: dict, lam: float) -> dict | None:
    return r["metrics"].get("roc", {}).get("rates", {}).get(roc_rate_key(lam))


def detection(runs: list[dict], lam: float) -> tuple[float, list[float], int, int]:
    """(P_D, delays, detections with the fault's surface most significant at the alarm, n)."""
    delays, right = [], 0
    for r in runs:
        o = _rate(r, lam)
        if o is not None and o["delay_s"] is not None:
            delays.append(o["delay_s"])
            right += o["alarm_surface"] == r["values"].get("faults[0].surface", "rudder")
    n = len(runs)
    return (len(delays) / n if n else float("nan")), delays, right, n


def false_alarms(free_runs: list[dict], lam: float) -> tuple[int, float]:
    """(false first alarms, hours watched) over fault-free runs, each flight once."""
    n, hours = 0, 0.0
    for r in free_runs:
        o = _rate(r, lam)
        if o is None:
            continue
        n += bool(o["false_alarm"])
        hours += o["at_risk_s"] / 3600.0
    return n, hours


def garwood_ucl(n: int, hours: float) -> float:
    """The 95 % upper confidence limit on a Poisson rate after n events in ``hours``."""
    return float(scipy.stats.chi2.ppf(0.95, 2 * n + 2) / 2.0 / hours)


def _unique_free(runs: list[dict]) -> list[dict]:
    """Fault-free runs, one per (arm, air, seed): a no-op loss on any surface is one flight."""
    seen: dict[tuple, dict] = {}
    for r in runs:
        if r["metrics"].get("roc", {}).get("fault_s") is not None:
            continue
        v = r["values"]
        key = (
            r["campaign"],
            r["law"],
            v.get("mismatch.turbulence.severity"),
            v.get("mismatch.seed"),
        )
        seen.setdefault(key, r)
    return list(seen.values())


def _delay_stats(d: list[float]) -> str:
    if not d:
        return "—"
    return f"{np.median(d):.2f} [{min(d):.2f}, {max(d):.2f}]"


def _fa_cell(n: int, h: float) -> str:
    if h <= 0:
        return f"{n} at the first evaluation" if n else "—"
    return f"{n} in {h:.3g} h (UCL {garwood_ucl(n, h):.3g})"


def _save(fig, path: Path, title: str | None, fontsize: float | None = 10) -> None:
    """Title ``fig`` (if ``title``), lay it out, write it to ``path`` and close it."""
    if title:
        fig.suptitle(title, **({} if fontsize is None else {"fontsize": fontsize}))
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def _panel_pd(ax, lam: np.ndarray, pd: list[float], **kw) -> None:
    ax.plot(lam, pd, **kw)


def _axes_rates(ax, ylabel: str, ylog: bool = False) -> None:
    ax.set_xscale("log")
    if ylog:
        ax.set_yscale("log")
    ax.set_xlabel("stated false-alarm rate λ (per flight hour)")
    ax.set_ylabel(ylabel)
    ax.grid(True, which="both", alpha=0.3)


def _fa_panel(ax, groups: dict[str, list[dict]], colours: dict[str, str]) -> None:
    """Measured false-alarm rate (or its 95 % upper limit when none) against λ, with y = λ."""
    lam = np.array(ROC_RATES_PER_H)
    unbounded = []
    for label, free in groups.items():
        meas, ucl = [], []
        for x in lam:
            n, h = false_alarms(free, x)
            meas.append(n / h if h > 0 and n > 0 else np.nan)
            ucl.append(garwood_ucl(n, h) if h > 0 else np.nan)
        c = colours[label]
        ax.plot(lam, meas, "o-", color=c, label=f"{label}: measured")
        ax.plot(lam, ucl, "v:", color=c, alpha=0.7, label=f"{label}: 95 % upper limit")
        if free and all(false_alarms(free, x)[1] <= 0 for x in lam):
            unbounded.append(label)
    if unbounded:  # every flight alarmed at its first evaluation: no time watched, no rate drawn
        ax.text(
            0.02,
            0.98,
            "alarm at every flight's first evaluation\n(rate unbounded, not drawn): "
            + ", ".join(unbounded),
            transform=ax.transAxes,
            va="top",
            fontsize=7,
        )
    ax.plot(lam, lam, "k-", lw=1, label="stated rate (y = λ)")
    _axes_rates(ax, "false alarms per flight hour", ylog=True)
    ax.set_title("false alarms (fault-free flight)")
    ax.legend(fontsize=7 if len(groups) <= 3 else 6, loc="lower right", ncol=1 + (len(groups) > 3))


SURFACE_COLOURS = {"elevator": "tab:blue", "aileron": "tab:orange", "rudder": "tab:green"}
#: Curves that coincide (detected at once at every λ) are drawn this far apart, for visibility.
OFFSET = {
    ("elevator", 0.0): 0.025,
    ("elevator", 0.5): 0.015,
    ("aileron", 0.0): 0.005,
    ("aileron", 0.5): -0.005,
    ("rudder", 0.0): -0.015,
    ("rudder", 0.5): -0.025,
}


def roc_loss(runs: list[dict], out: Path, free_runs: list[dict], tag: str = "") -> None:
    """Figures and tables: losses of each surface (η 0 and 0.5) in each air; the false alarms.

    The false alarms pool the campaign's fault-free flights with ``free_runs`` (glr-false-alarms).
    ``tag`` names the configuration (``-robust``): ``roc-loss{tag}.png``; the false-alarm figure
    is drawn for the plain test only (the robust one's is ``false-alarms-robust.png``).
    """
    lam = np.array(ROC_RATES_PER_H)
    fig, axes = plt.subplots(2, 3, figsize=(15, 8.5), sharex=True)
    print(f"\n#### Losses, no manoeuvre (glr-roc{tag})\n")
    shown = (0.001, 1.0, 100.0, 1000.0)
    head = " | ".join(f"λ = {x:g}/h" for x in shown)
    print(f"| air | fault | {head} |")
    print("|---|---|" + "---|" * len(shown))
    for col, sev in enumerate(SEVERITIES):
        for eta in (0.0, 0.5):
            for surf in SURFACES:
                cell = [
                    r
                    for r in runs
                    if r["values"]["mismatch.turbulence.severity"] == sev
                    and r["values"]["faults[0].surface"] == surf
                    and r["values"]["faults[0].eta"] == eta
                ]
                if not cell:
                    continue
                pd, med, texts = [], [], []
                for x in lam:
                    p, d, right, n = detection(cell, x)
                    pd.append(p)
                    med.append(np.median(d) if d else np.nan)
                    if x in shown:
                        texts.append(f"{len(d)}/{n} ({right}), {_delay_stats(d)} s")
                kw = {
                    "color": SURFACE_COLOURS[surf],
                    "ls": "-" if eta == 0.0 else "--",
                    "marker": MARKERS[surf],
                    "mfc": "none" if eta else None,
                    "label": f"{surf} lost" if eta == 0.0 else f"{surf} η = 0.5",
                }
                axes[0, col].plot(lam, np.array(pd) + OFFSET[(surf, eta)], **kw)
                axes[1, col].plot(lam, med, **kw)
                print(f"| {sev} | {surf} η = {eta:g} | " + " | ".join(texts) + " |")
        faulty = [
            r
            for r in runs
            if r["values"]["mismatch.turbulence.severity"] == sev
            and r["metrics"]["roc"]["fault_s"] is not None
        ]
        early = sum(
            all((_rate(r, x) or {}).get("false_alarm", False) for x in lam if _rate(r, x))
            for r in faulty
        )
        if faulty and early:
            axes[0, col].text(
                0.5,
                0.5,
                f"{early} of {len(faulty)} faulty flights raised\na false alarm before the "
                "fault\nat every λ (false-alarms.png)",
                transform=axes[0, col].transAxes,
                ha="center",
                fontsize=9,
            )
        axes[0, col].set_title(f"{sev} air: detected within 15 s of the fault")
        _axes_rates(axes[0, col], "detection probability")
        axes[0, col].set_ylim(-0.05, 1.05)
        axes[1, col].set_title(f"{sev} air: median delay of the detected")
        _axes_rates(axes[1, col], "alarm after the fault (s)")
        axes[1, col].set_ylim(0, 15)
    axes[0, 0].legend(fontsize=8, loc="center left")
    _save(
        fig,
        out / f"roc-loss{tag}.png",
        f"GLR test{' (robust)' if tag else ''}, losses at 10 s with no manoeuvre (exact plant, "
        "filter designed for moderate "
        "air, 4 seeds per cell; a run whose first alarm precedes the fault is no detection; "
        "coinciding curves offset by up to ±0.025)",
    )

    free = _unique_free(runs) + _unique_free(free_runs)
    groups = {
        f"{sev} air": [r for r in free if r["values"]["mismatch.turbulence.severity"] == sev]
        for sev in SEVERITIES
    }
    if not tag:
        fig, ax = plt.subplots(figsize=(7.5, 5.5))
        _fa_panel(ax, groups, {f"{sev} air": COLOURS[sev] for sev in SEVERITIES})
        ax.set_title(
            f"GLR test, fault-free flight ({sum(len(g) for g in groups.values())} flights, "
            "no manoeuvre)"
        )
        _save(fig, out / "false-alarms.png", None)
    print("\nFalse alarms (each fault-free flight once):\n")
    print("| air | flights | " + " | ".join(f"λ = {x:g}/h" for x in lam) + " |")
    print("|---|---|" + "---|" * len(lam))
    for sev, g in groups.items():
        cells = " | ".join(_fa_cell(*false_alarms(g, x)) for x in lam)
        print(f"| {sev} | {len(g)} | {cells} |")


def roc_arms(
    runs: list[dict],
    out: Path,
    name: str,
    title: str,
    arm_of,
    arms: dict[str, str],
    axes=None,
    tag: str = "",
    extra_free: list[dict] | None = None,
) -> None:
    """Figure and table for a campaign whose arms are fault kinds or plants (one air or three).

    With ``axes`` (a row of three) it draws there, its panel titles led by ``tag``, and leaves the
    figure to the caller. ``extra_free`` (fault-free flights of another campaign, its arms among
    ``arms``) are pooled into the false-alarm panel and table.
    """
    lam = np.array(ROC_RATES_PER_H)
    own = axes is None
    if own:
        fig, axes = plt.subplots(1, 3, figsize=(15, 4.8))
    print(f"\n#### {title}\n")
    head = " | ".join(f"λ = {x:g}/h" for x in (0.001, 1.0, 100.0, 1000.0))
    print(f"| arm | air | fault | {head} |")
    print("|---|---|---|" + "---|" * 4)
    styles = ["-", "--", ":", "-.", (0, (5, 1))]
    markers = ["o", "s", "^", "v", "D"]
    cells: dict[tuple, list[dict]] = defaultdict(list)
    for r in runs:
        if r["metrics"].get("roc", {}).get("fault_s") is None:
            continue
        v = r["values"]
        key = (
            arm_of(r),
            v.get("mismatch.turbulence.severity", "moderate"),
            v.get("faults[0].surface", "rudder"),
        )
        cells[key].append(r)
    arm_names = list(arms)
    order = sorted(cells, key=lambda k: (arm_names.index(k[0]), k[1], k[2]))
    for arm, sev, surf in order:
        texts = []
        for x in (0.001, 1.0, 100.0, 1000.0):
            _, d, right, n = detection(cells[(arm, sev, surf)], x)
            texts.append(f"{len(d)}/{n} ({right}), {_delay_stats(d)} s")
        print(f"| {arms[arm]} | {sev} | {surf} | " + " | ".join(texts) + " |")
    # the figure: each arm in each air, its surfaces pooled
    pooled: dict[tuple, list[dict]] = defaultdict(list)
    for (arm, sev, _), cell in cells.items():
        pooled[(arm, sev)] += cell
    several_airs = len({k[1] for k in pooled}) > 1
    drawn = [a for a in arm_names if any(k[0] == a for k in pooled)]  # arms with faulty flights
    top = 0.0
    for arm, sev in sorted(pooled, key=lambda k: (arm_names.index(k[0]), SEVERITIES.index(k[1]))):
        cell = pooled[(arm, sev)]
        pd, med = [], []
        for x in lam:
            p, d, _, _ = detection(cell, x)
            pd.append(p)
            med.append(np.median(d) if d else np.nan)
        i = arm_names.index(arm)
        surfaces = sorted({r["values"].get("faults[0].surface", "rudder") for r in cell})
        kw = {
            "color": COLOURS[sev] if several_airs else f"C{i}",
            "ls": styles[i % 5],
            "marker": markers[i % 5],
        }
        label = (
            f"{arms[arm]}, {sev} air"
            if several_airs
            else f"{arms[arm]} ({len(cell)} flights: {', '.join(surfaces)} lost)"
        )
        j = drawn.index(arm)
        shift = (j - (len(drawn) - 1) / 2.0) * 0.02  # coinciding curves drawn apart
        axes[0].plot(lam, np.array(pd) + shift, label=label, **kw)
        axes[1].plot(lam, med, label=label, **kw)
        top = max(top, float(np.nanmax(med)) if np.isfinite(med).any() else 0.0)
    spread = (len(drawn) - 1) / 2.0 * 0.02
    axes[0].set_title(
        f"{tag}detected within 15 s of the fault (curves offset ≤ ±{spread:.2g})", fontsize=10
    )
    _axes_rates(axes[0], "detection probability")
    axes[0].set_ylim(-0.05, 1.05)
    axes[0].legend(fontsize=6.5, loc="lower right")
    axes[1].set_title(f"{tag}median delay of the detected", fontsize=10)
    _axes_rates(axes[1], "alarm after the fault (s)")
    axes[1].set_ylim(0, min(15.0, max(2.0, 1.15 * top)))
    if not np.isfinite(top) or top == 0.0:
        axes[1].text(
            0.5, 0.5, "nothing detected", transform=axes[1].transAxes, ha="center", fontsize=11
        )
    free = _unique_free(runs) + _unique_free(extra_free or [])
    groups: dict[str, list[dict]] = {arms[a]: [] for a in arms}
    for r in free:
        groups[arms[arm_of(r)]].append(r)
    groups = {k: g for k, g in groups.items() if g}
    if not groups:  # no fault-free arm: the flights until the fault, once per (air, seed)
        seen: dict[tuple, dict] = {}
        for r in runs:
            v = r["values"]
            seen.setdefault((v.get("mismatch.turbulence.severity"), v.get("mismatch.seed")), r)
        groups = {
            f"{sev} air": [
                r for r in seen.values() if r["values"].get("mismatch.turbulence.severity") == sev
            ]
            for sev in SEVERITIES
        }
        colours = {f"{sev} air": COLOURS[sev] for sev in SEVERITIES}
        _fa_panel_prefault(axes[2], groups, colours)
    else:
        colours = {arms[a]: f"C{i}" for i, a in enumerate(arm_names)}
        _fa_panel(axes[2], dict(groups), colours)
        print("\nFalse alarms (each fault-free flight once):\n")
        print("| plant | " + " | ".join(f"λ = {x:g}/h" for x in lam) + " |")
        print("|---|" + "---|" * len(lam))
        for label, g in groups.items():
            print(f"| {label} | " + " | ".join(_fa_cell(*false_alarms(g, x)) for x in lam) + " |")
    if tag:
        axes[2].set_title(f"{tag}{axes[2].get_title()}", fontsize=10)
    if own:
        _save(fig, out / name, title, fontsize=None)


def isolation(runs: list[dict], arm_of, arms: dict[str, str]) -> None:
    """At the campaign's own stated rate: what the first and last declarations named."""
    cells: dict[tuple, list[dict]] = defaultdict(list)
    for r in runs:
        if r["metrics"].get("roc", {}).get("fault_s") is None:
            continue
        v = r["values"]
        key = (
            list(arms).index(arm_of(r)),
            v.get("mismatch.turbulence.severity", "moderate"),
            v.get("faults[0].surface", "rudder"),
            v.get("faults[0].eta", ""),
        )
        cells[key].append(r)
    print("\nDeclarations at the runs' own rate (0.001 per hour):\n")
    print(
        "| arm | air | fault | false declaration before the fault | first declaration after "
        "it: right surface / right kind | last declaration's kind on the faulty surface | "
        "later declarations on another surface |"
    )
    print("|---|---|---|---|---|---|---|")
    for key in sorted(cells):
        cell = cells[key]
        before = after_other = right_surface = right_kind = 0
        finals: dict[str, int] = defaultdict(int)
        for r in cell:
            t_f = r["metrics"]["roc"]["fault_s"]
            d = r["metrics"]["diagnosis"]
            early = d["first_false_alarm_s"] is not None and d["first_false_alarm_s"] < t_f
            before += early
            if not early and d["first"]["time_s"] is not None:
                right_surface += bool(d["first"]["surface_ok"])
                right_kind += bool(d["first"]["surface_ok"] and d["first"]["kind_ok"])
            if d["final"]["kind"] is not None:
                finals[d["final"]["kind"]] += 1
            after_other += d["false_alarms"] > 0 and not early
        fault = f"{key[2]}" + (f" η = {key[3]:g}" if key[3] != "" else "")
        fin = ", ".join(f"{k} {n}" for k, n in sorted(finals.items())) or "—"
        print(
            f"| {arms[list(arms)[key[0]]]} | {key[1]} | {fault} | {before}/{len(cell)} | "
            f"{right_surface} / {right_kind} | {fin} | {after_other} |"
        )


def _fa_panel_prefault(ax, groups: dict[str, list[dict]], colours: dict[str, str]) -> None:
    """False alarms before the fault (runs that share a seed counted once)."""
    _fa_panel(ax, groups, colours)
    n = sum(len(g) for g in groups.values())
    ax.set_title(f"false alarms before the fault ({n} flights)")


def npa(runs: list[dict]) -> None:
    """NPA with the GLR test against the assumed diagnosis, paired by sample."""
    by: dict[int, dict[str, dict]] = defaultdict(dict)
    for r in runs:
        by[r["sample"]]["assumed" if r["law"] == "assumed" else "glr"] = r
    print("\n#### NPA: GLR diagnoser against the assumed diagnosis (glr-npa-vs-assumed)\n")
    print(
        "| air | pairs | pass GLR | pass assumed | GLR pass, assumed fail | GLR fail, assumed "
        "pass | McNemar exact p | J GLR, median [min, max] | J assumed, median [min, max] | "
        "J GLR > J assumed | sign test p | declared (GLR): delay (s) | GLR false declarations |"
    )
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    groups: dict[str, list[tuple[dict, dict]]] = defaultdict(list)
    for pair in by.values():
        if len(pair) == 2:
            sev = pair["glr"]["values"]["mismatch.turbulence.severity"]
            groups[sev].append((pair["glr"], pair["assumed"]))
    groups["all"] = [p for s in SEVERITIES for p in groups.get(s, [])]
    for sev in (*SEVERITIES, "all"):
        pairs = groups.get(sev, [])
        if not pairs:
            continue
        pg = [g["verdict"] == "pass" for g, _ in pairs]
        pa = [a["verdict"] == "pass" for _, a in pairs]
        b = sum(x and not y for x, y in zip(pg, pa, strict=True))
        c = sum(y and not x for x, y in zip(pg, pa, strict=True))
        p_mc = scipy.stats.binomtest(b, b + c, 0.5).pvalue if b + c else 1.0
        Jg = [g["metrics"]["post_fault"]["cost_J"] for g, _ in pairs]
        Ja = [a["metrics"]["post_fault"]["cost_J"] for _, a in pairs]
        more = sum(x > y for x, y in zip(Jg, Ja, strict=True))
        ties = sum(x == y for x, y in zip(Jg, Ja, strict=True))
        n_sign = len(pairs) - ties
        p_sign = scipy.stats.binomtest(more, n_sign, 0.5).pvalue if n_sign else 1.0
        delays = [g["metrics"]["diagnosis"]["first"]["delay_s"] for g, _ in pairs]
        got = [d for d in delays if d is not None]
        dtext = f"{len(got)}/{len(pairs)}, {_delay_stats(got)}"
        fa = [g["metrics"]["diagnosis"]["false_alarms"] for g, _ in pairs]
        fa_text = f"{sum(fa)} in {sum(x > 0 for x in fa)} runs"
        print(
            f"| {sev} | {len(pairs)} | {sum(pg)} | {sum(pa)} | {b} | {c} | {p_mc:.3g} | "
            f"{np.median(Jg):.4g} [{min(Jg):.4g}, {max(Jg):.4g}] | "
            f"{np.median(Ja):.4g} [{min(Ja):.4g}, {max(Ja):.4g}] | {more}/{n_sign} | "
            f"{p_sign:.3g} | {dtext} | {fa_text} |"
        )
    print("\nFailed criteria (runs failing each):\n")
    print("| criterion | GLR | assumed |")
    print("|---|---|---|")
    count: dict[str, list[int]] = defaultdict(lambda: [0, 0])
    for s_ in SEVERITIES:
        for g, a in groups.get(s_, []):
            for j, r in enumerate((g, a)):
                for why in {w.split(":")[0] for w in r["reasons"]}:
                    count[why][j] += 1
    for why, (ng, na) in sorted(count.items()):
        print(f"| {why} | {ng} | {na} |")


def false_alarms_compare(configs: dict[str, list[dict]], out: Path) -> None:
    """``false-alarms-robust.png``: the fault-free rates by air, one panel per configuration."""
    lam = np.array(ROC_RATES_PER_H)
    fig, axes = plt.subplots(1, len(configs), figsize=(7 * len(configs), 5.5), sharey=True)
    axes = np.atleast_1d(axes)
    print("\n#### False alarms, plain and robust (fault-free flights, each once)\n")
    print("| configuration | air | flights | " + " | ".join(f"λ = {x:g}/h" for x in lam) + " |")
    print("|---|---|---|" + "---|" * len(lam))
    for ax, (config, free) in zip(axes, configs.items(), strict=True):
        groups = {
            f"{sev} air": [r for r in free if r["values"]["mismatch.turbulence.severity"] == sev]
            for sev in SEVERITIES
        }
        _fa_panel(ax, groups, {f"{sev} air": COLOURS[sev] for sev in SEVERITIES})
        ax.set_title(f"{config}: {len(free)} fault-free flights of 60 s, no manoeuvre")
        ax.set_ylim(1e-3, 1e5)
        for label, g in groups.items():
            cells = " | ".join(_fa_cell(*false_alarms(g, x)) for x in lam)
            print(f"| {config} | {label} | {len(g)} | {cells} |")
    _save(
        fig,
        out / "false-alarms-robust.png",
        "GLR test, false alarms in fault-free flight against the stated rate\n"
        "(no solid line where no alarm was raised: the dotted line is then the 95 % upper limit)",
    )


def mismatch_summary(
    configs: dict[str, list[dict]], plants: dict[str, str], extra: dict[str, list[dict]]
) -> None:
    """Per configuration and plant: false alarms per hour and detection at 0.001 and 1 per hour.

    The false alarms pool each configuration's fault-free flights of the ROC campaign with its
    ``extra`` ones (glr-false-alarms-mismatch).
    """
    shown = (0.001, 1.0)
    print("\n#### Mismatched plants, plain and robust (moderate air)\n")
    print(
        "| configuration | plant | "
        + " | ".join(f"false alarms at λ = {x:g}/h (fault-free flights)" for x in shown)
        + " | "
        + " | ".join(f"detected at λ = {x:g}/h, median [min, max] delay (s)" for x in shown)
        + " |"
    )
    print("|---|---|" + "---|" * 2 * len(shown))
    for config, runs in configs.items():
        free = _unique_free(runs) + _unique_free(extra.get(config, []))
        for arm, label in plants.items():
            g = [r for r in free if r["law"] == arm]
            faulty = [
                r
                for r in runs
                if r["law"] == arm and r["metrics"].get("roc", {}).get("fault_s") is not None
            ]
            if not g and not faulty:
                continue
            fa = []
            for x in shown:
                n, h = false_alarms(g, x)
                fa.append(f"{len(g)}: " + _fa_cell(n, h))
            det = []
            for x in shown:
                _, d, right, n = detection(faulty, x)
                det.append(f"{len(d)}/{n} ({right}), {_delay_stats(d)}" if n else "—")
            print(f"| {config} | {label} | " + " | ".join(fa) + " | " + " | ".join(det) + " |")


def exceedances(free_runs: list[dict], lam: float) -> tuple[int, float]:
    """(evaluations whose level is below λ, hours watched) over fault-free runs.

    Counted over each run's whole fault-free part as flown (set for its own, smallest rate): the
    hours are those watched at that rate. The union bound gives the count a mean of at most λ T.
    """
    n, hours = 0, 0.0
    for r in free_runs:
        o, own = _rate(r, lam), _rate(r, r["metrics"]["roc"]["stated_per_h"])
        if o is None or own is None:
            continue
        n += o["exceedances"]
        hours += own["at_risk_s"] / 3600.0
    return n, hours


def _poisson_p(n: int, mean: float) -> float:
    """P(N >= n) for N Poisson with ``mean``: small when n is more than the mean allows."""
    return float(scipy.stats.poisson.sf(n - 1, mean)) if n > 0 else 1.0


_LONG_HEADER = (
    "| configuration | flights | λ (per h) | first alarms n in T h (95 % UCL per h) | "
    "evaluations below λ | union bound λT | p (count ≥ observed at λT) |\n"
    "|---|---|---|---|---|---|---|"
)


def _long_rows(label: str, free: list[dict]) -> list[tuple[int, float]]:
    """Print one group's rows of the over-hours table; return its (exceedances, hours) per λ."""
    e = [exceedances(free, x) for x in ROC_RATES_PER_H]
    for x, (ne, he) in zip(ROC_RATES_PER_H, e, strict=True):
        n, h = false_alarms(free, x)
        print(f"| {label} | {len(free)} | {x:g} | {_fa_cell(n, h)} | {ne} | "
              f"{x * he:.3g} | {_poisson_p(ne, x * he):.3g} |")  # fmt: skip
    return e


def hours_table(title: str, runs: list[dict], base: str) -> None:
    """Print an over-hours table of one campaign: a block of rows per arm and air.

    ``base`` names the arm of the campaign's own scenario; the air is named where the campaign
    varies it.
    """
    print(f"\n#### {title}\n")
    print(_LONG_HEADER)
    key = "mismatch.turbulence.severity"
    groups: dict[tuple[str, str | None], list[dict]] = {}
    for r in _unique_free(runs):
        groups.setdefault((r["law"], r["values"].get(key)), []).append(r)
    order = {sev: i for i, sev in enumerate(SEVERITIES)}
    for (arm, sev), free in sorted(groups.items(), key=lambda kv: (kv[0][0], order.get(kv[0][1]))):
        _long_rows(f"{arm or base}" + (f", {sev} air" if sev else ""), free)


def long_flight(groups: dict[str, dict[str, list[dict]]], out: Path) -> None:
    """``false-alarms-long.png`` and its table: hours of fault-free flight, each rate tested.

    ``groups``: configuration -> (label -> fault-free runs). For each stated rate λ: the false
    first alarms n in the hours watched T (Garwood's 95 % upper limit), and the evaluations
    below λ against the union bound's mean λ T with the one-sided Poisson p-value of the count
    (p < 0.05: the count is more than a rate of λ allows, at 95 % confidence).
    """
    lam = np.array(ROC_RATES_PER_H)
    fig, axes = plt.subplots(1, len(groups), figsize=(7 * len(groups), 5.5), sharey=True)
    axes = np.atleast_1d(axes)
    print("\n#### False alarms over hours of fault-free flight (glr-false-alarms-long, "
          "glr-false-alarms-mismatch-robust-long)\n")  # fmt: skip
    print(_LONG_HEADER)
    for ax, (config, by_label) in zip(axes, groups.items(), strict=True):
        colours = dict(zip(by_label, ("tab:green", "tab:orange", "tab:purple", "tab:blue"),
                           strict=False))  # fmt: skip
        _fa_panel(ax, by_label, colours)
        for label, free in by_label.items():
            e = _long_rows(f"{config}, {label}", free)
            ax.plot(lam, [n / h if n else np.nan for n, h in e], "x--", color=colours[label],
                    alpha=0.6, label=f"{label}: evaluations below λ per hour")  # fmt: skip
        hours = sum(exceedances(f, lam[0])[1] for f in by_label.values())
        ax.set_title(f"{config}: {sum(map(len, by_label.values()))} fault-free flights, "
                     f"{hours:.2f} h watched")  # fmt: skip
        ax.set_ylim(1e-3, 1e5)
        ax.legend(fontsize=6, loc="upper left")
    _save(
        fig,
        out / "false-alarms-long.png",
        "GLR test over hours of fault-free flight (600 s flights, no manoeuvre): first alarms "
        "and evaluations below λ, per hour, against the stated rate λ\n(no solid line where no "
        "alarm was raised: the dotted line is then the 95 % upper limit)",
    )


def design_compare(designs: dict[str, list[dict]]) -> None:
    """Losses in severe air, the filter designed for moderate or for severe air: the same seeds."""
    shown = (0.001, 1.0)
    print("\n#### Severe air: the filter designed for moderate or for severe air (glr-roc, "
          "glr-roc-severe-design)\n")  # fmt: skip
    print("| fault | " + " | ".join(f"{d}, λ = {x:g}/h" for d in designs for x in shown) + " |")
    print("|---|" + "---|" * len(designs) * len(shown))
    for eta in (0.0, 0.5):
        for surf in SURFACES:
            cells = []
            for runs in designs.values():
                faulty = [
                    r
                    for r in runs
                    if r["values"]["faults[0].surface"] == surf
                    and r["values"]["faults[0].eta"] == eta
                ]
                for x in shown:
                    _, d, right, n = detection(faulty, x)
                    cells.append(f"{len(d)}/{n} ({right}), {_delay_stats(d)}")
            print(f"| {surf} η = {eta:g} | " + " | ".join(cells) + " |")
    for label, runs in designs.items():
        free = _unique_free(runs)
        cells = ", ".join(f"λ = {x:g}/h: " + _fa_cell(*false_alarms(free, x)) for x in shown)
        print(f"\n{label}, fault-free flights ({len(free)} × 25 s): {cells}")


def main() -> None:
    """Print the tables and write the figures."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("results", type=Path, help="the folder holding the campaigns' output folders")
    ap.add_argument(
        "--figures", type=Path, default=HERE, help="where to write the figures (default: docs/fdi/)"
    )
    args = ap.parse_args()
    res = args.results
    out = args.figures
    out.mkdir(parents=True, exist_ok=True)
    if (res / "glr-roc").is_dir():
        extra = res / "glr-false-alarms"
        roc_loss(records(res / "glr-roc"), out, records(extra) if extra.is_dir() else [])
        isolation(records(res / "glr-roc"), lambda r: r["law"], {"": "loss"})
    if (res / "glr-roc-robust").is_dir():  # the robust configuration, the same samples
        roc_loss(records(res / "glr-roc-robust"), out, [], tag="-robust")
        isolation(records(res / "glr-roc-robust"), lambda r: r["law"], {"": "loss"})
    kinds = {"": "rudder loss", "stuck": "rudder stuck 0.01 rad", "floating": "rudder floating"}
    for tag in ("", "-robust"):
        if (res / f"glr-roc-kinds{tag}").is_dir():
            roc_arms(
                records(res / f"glr-roc-kinds{tag}"),
                out,
                f"roc-kinds{tag}.png",
                f"GLR test{' (robust)' if tag else ''}, rudder faults at 10 s, no manoeuvre: "
                "loss, stuck 0.01 rad, floating",
                lambda r: r["law"],
                kinds,
            )
            isolation(records(res / f"glr-roc-kinds{tag}"), lambda r: r["law"], kinds)
    plants = {
        "": "nominal plant",
        "lateral-30": "lateral −30 %",
        "lateral+30": "lateral +30 %",
        "longitudinal-20": "longitudinal −20 %",
        "longitudinal+20": "longitudinal +20 %",
    }
    if (res / "glr-roc-mismatch").is_dir():
        roc_arms(
            records(res / "glr-roc-mismatch"),
            out,
            "roc-mismatch.png",
            "GLR test on mismatched plants (moderate air, losses at 10 s, no manoeuvre)",
            lambda r: r["law"],
            plants,
        )
        isolation(records(res / "glr-roc-mismatch"), lambda r: r["law"], plants)
    # plain beside robust: the same samples; the diagnoser's stated uncertainty is the one change
    both = {
        c: res / f"glr-roc-mismatch{s}"
        for c, s in (("plain", ""), ("robust", "-robust"))
        if (res / f"glr-roc-mismatch{s}").is_dir()
    }
    fa_mm = {
        c: records(res / f"glr-false-alarms-mismatch{s}")
        for c, s in (("plain", ""), ("robust", "-robust"))
        if (res / f"glr-false-alarms-mismatch{s}").is_dir()
    }
    all_plants = {**plants, "mass+15": "mass +15 %", "cg-aft-10": "c.g. 0.10 MAC aft"}
    if "robust" in both:
        fig, axes = plt.subplots(len(both), 3, figsize=(15, 4.6 * len(both)), squeeze=False)
        for row, (config, folder) in enumerate(both.items()):
            roc_arms(
                records(folder),
                out,
                "",
                f"GLR test ({config}) on mismatched plants",
                lambda r: r["law"],
                all_plants,
                axes=axes[row],
                tag=f"{config}: ",
                extra_free=fa_mm.get(config),
            )
            if config == "robust":
                isolation(records(folder), lambda r: r["law"], plants)
        _save(
            fig,
            out / "roc-mismatch-robust.png",
            "GLR test on mismatched plants, plain (top) and robust (bottom: model_uncertainty "
            "lateral ±30 %, longitudinal ±35 %, control ±15 %, bias states); moderate air, losses "
            "at 10 s, no manoeuvre, 3 seeds",
        )
        mismatch_summary({c: records(f) for c, f in both.items()}, all_plants, fa_mm)
    fa = {
        c: res / f"glr-false-alarms{s}"
        for c, s in (("plain", ""), ("robust", "-robust"))
        if (res / f"glr-false-alarms{s}").is_dir()
    }
    if "robust" in fa:
        false_alarms_compare({c: _unique_free(records(f)) for c, f in fa.items()}, out)
    long = {}
    if (res / "glr-false-alarms-long").is_dir():
        free = _unique_free(records(res / "glr-false-alarms-long"))
        long["plain, nominal plant"] = {
            f"{sev} air": [r for r in free if r["values"]["mismatch.turbulence.severity"] == sev]
            for sev in ("light", "moderate")
        }
    if (res / "glr-false-alarms-mismatch-robust-long").is_dir():
        free = _unique_free(records(res / "glr-false-alarms-mismatch-robust-long"))
        long["robust, moderate air"] = {
            "nominal plant": [r for r in free if r["law"] == ""],
            "six mismatch sets, pooled": [r for r in free if r["law"] != ""],
        }
    if (res / "glr-false-alarms-severe-design").is_dir():
        free = _unique_free(records(res / "glr-false-alarms-severe-design"))
        long["plain, designed for severe air"] = {"severe air": free}
    if long:
        long_flight(long, out)
    if (res / "glr-roc-severe-design").is_dir() and (res / "glr-roc").is_dir():
        severe = [
            r
            for r in records(res / "glr-roc")
            if r["values"]["mismatch.turbulence.severity"] == "severe"
        ]
        by_design = {
            "designed for moderate air": severe,
            "designed for severe air": records(res / "glr-roc-severe-design"),
        }
        design_compare(by_design)
    for name, title, base in (
        ("glr-false-alarms-jsbsim", "False alarms on the JSBSim plant", "plain"),
        ("glr-false-alarms-jsbsim-severe-design",
         "On JSBSim, designed for severe air, in severe air", "plain"),
        ("glr-false-alarms-mismatch-robust-more",
         "False alarms, robust, longitudinal ±30 % and flight condition", "nominal plant"),
    ):  # fmt: skip
        if (res / name).is_dir():
            hours_table(f"{title} ({name})", records(res / name), base)
    if (res / "glr-npa-vs-assumed").is_dir():
        npa(records(res / "glr-npa-vs-assumed"))


if __name__ == "__main__":
    main()
