"""A campaign's outputs: the table, ``report.md`` and its figures, and the worst cases' files.

Everything here is computed from the stored records and the manifest alone, so ``ftcsim campaign
report DIR`` rewrites it after a change of the ``report:`` section without flying anything.

The report holds:

- the pass rate of every strategy (per plant) with its 95 % Wilson score interval, and the paired
  comparison of each strategy against the reference (``none`` if flown) on the *same* samples:
  how many samples only one of the two passes, with the exact McNemar test of that asymmetry;
- the pass rate per varied parameter, binned, per strategy, with Wilson intervals;
- 2-D robustness maps of chosen parameter pairs: the binned pass rate as colour, every sample
  marked (failures as crosses), or a metric as colour;
- the empirical CDFs of key metrics per strategy;
- the worst runs by a chosen metric, each with its exact scenario file (``worst/<id>.yaml``, which
  ``ftcsim run`` flies as is) and the ``ftcsim campaign replay`` command;
- the worst case of the worst-case search, next to the worst Monte-Carlo sample;
- with ``output.margins`` set, the linear prediction beside the verdict: the confusion table of
  the linear clearance criterion against the verdict and the runs where they disagree
  (:mod:`ftcsim.harness.campaign.margins_report`).
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from ftcsim.controllers.strategies import STRATEGIES
from ftcsim.harness.campaign.margins_report import margins_section
from ftcsim.harness.campaign.search import population_size
from ftcsim.harness.campaign.spec import (
    Campaign,
    Choice,
    Grid,
    Integers,
    LogUniform,
    Normal,
    TruncNormal,
    Uniform,
    Variable,
    campaign_from_raw,
    law_settings,
    metric_value,
    scenario_name,
    scenario_raw_for,
)
from ftcsim.harness.campaign.store import CampaignStore, write_text_atomic
from ftcsim.harness.campaign.table import write_table
from ftcsim.harness.runtime.errors import InputError

__all__ = ["write_outputs", "wilson_interval", "Written", "REPORT"]

REPORT = "report.md"
FIGURES = "figures"
WORST = "worst"
_Z95 = 1.959963984540054  # two-sided 95 % normal quantile
_PASS, _FAIL = "tab:green", "tab:red"


def wilson_interval(passed: int, n: int, z: float = _Z95) -> tuple[float, float]:
    """The Wilson score interval of a binomial proportion (Wilson, JASA 22, 1927).

    Parameters
    ----------
    passed, n : int
        Successes and trials (``n`` > 0).
    z : float
        Normal quantile (1.96: 95 %).

    Returns
    -------
    (float, float)
        Lower and upper bounds, within [0, 1].
    """
    p = passed / n
    denom = 1.0 + z * z / n
    centre = (p + z * z / (2 * n)) / denom
    half = z / denom * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n))
    lo = 0.0 if passed == 0 else max(0.0, centre - half)  # exact at the ends (no rounding)
    hi = 1.0 if passed == n else min(1.0, centre + half)
    return lo, hi


@dataclass
class Written:
    """What :func:`write_outputs` wrote, and the lines the console prints."""

    files: list[Path] = field(default_factory=list)
    summary_lines: list[str] = field(default_factory=list)
    skipped: list[tuple[Path, str]] = field(default_factory=list)  # files left out, and why


@dataclass(frozen=True)
class _Group:
    """The runs of one arm on one plant: a strategy of the base law, or a law arm (``law``)."""

    plant: str
    strategy: str  # the arm: the base law's strategy, or the law arm's label
    label: str
    records: list[dict]  # in sample order
    law: str = ""  # the law arm's label ('' for the base scenario's law)
    law_index: int = 0  # its place among the law arms (its colour and marker)


def _arm(record: dict) -> str:
    """A record's arm: its law arm's label, or the base law's strategy."""
    return record.get("law") or record["strategy"]


def _groups(records: list[dict]) -> list[_Group]:
    plants = list(dict.fromkeys(r["plant"] for r in records))
    order = {s: i for i, s in enumerate(STRATEGIES)}
    laws = list(dict.fromkeys(r["law"] for r in records if r.get("law")))
    order.update({a: len(STRATEGIES) + i for i, a in enumerate(laws)})
    arms = sorted({_arm(r) for r in records}, key=lambda s: order.get(s, 99))
    out = []
    for p in plants:
        for s in arms:
            rs = sorted(
                (r for r in records if r["plant"] == p and _arm(r) == s),
                key=lambda r: r["sample"],
            )
            if rs:
                law = s if s in laws else ""
                index = laws.index(s) if law else 0
                out.append(_Group(p, s, s if len(plants) == 1 else f"{s} on {p}", rs, law, index))
    return out


def _metric(record: dict, path: str) -> float | None:
    return metric_value(record.get("metrics", {}), path)


def _passed(record: dict) -> bool:
    return record["verdict"] == "pass"


_COLOURS = {"none": "tab:gray", "direct": "tab:orange", "npa": "tab:blue", "ideal": "tab:purple"}
_MARKERS = {"none": "s", "direct": "^", "npa": "o", "ideal": "D"}
# law arms, in their order in the campaign
_LAW_COLOURS = ("tab:green", "tab:red", "tab:brown", "tab:pink", "tab:olive", "tab:cyan")
_LAW_MARKERS = ("v", "P", "X", "*", "h", "<")


def _style(g: _Group) -> dict:
    if g.law:
        k = g.law_index % len(_LAW_COLOURS)
        return {"color": _LAW_COLOURS[k], "marker": _LAW_MARKERS[k]}
    return {"color": _COLOURS.get(g.strategy, "k"), "marker": _MARKERS.get(g.strategy, "o")}


# ------------------------------------------------------------------ binning


@dataclass(frozen=True)
class _Bins:
    """How one parameter is binned: discrete values, or edges."""

    discrete: list[Any] | None
    edges: np.ndarray | None
    log: bool = False

    def index(self, values: list[Any]) -> np.ndarray:
        if self.discrete is not None:
            pos = {json.dumps(v): i for i, v in enumerate(self.discrete)}
            return np.array([pos.get(json.dumps(v), -1) for v in values])
        x = np.asarray(values, dtype=float)
        k = np.searchsorted(self.edges, x, side="right") - 1
        return np.clip(k, 0, len(self.edges) - 2)

    @property
    def count(self) -> int:
        return len(self.discrete) if self.discrete is not None else len(self.edges) - 1

    def centres(self) -> np.ndarray:
        if self.discrete is not None:
            return np.arange(len(self.discrete), dtype=float)
        if self.log:
            return np.sqrt(self.edges[:-1] * self.edges[1:])
        return 0.5 * (self.edges[:-1] + self.edges[1:])


def _bins_for(v: Variable, values: list[Any], n_bins: int) -> _Bins:
    d = v.dist
    distinct = sorted(set(map(json.dumps, values)), key=lambda s: _sort_key(json.loads(s)))
    if isinstance(d, Grid | Choice) or (isinstance(d, Integers) and len(distinct) <= 12):
        return _Bins([json.loads(s) for s in distinct], None)
    if isinstance(d, Uniform | TruncNormal):
        return _Bins(None, np.linspace(d.low, d.high, n_bins + 1))
    if isinstance(d, LogUniform):
        return _Bins(None, np.geomspace(d.low, d.high, n_bins + 1), log=True)
    if isinstance(d, Integers):
        return _Bins(None, np.linspace(d.low, d.high + 1, n_bins + 1))
    assert isinstance(d, Normal)
    x = np.asarray(values, dtype=float)
    return _Bins(None, np.quantile(x, np.linspace(0.0, 1.0, n_bins + 1)))


def _sort_key(v: Any) -> tuple:
    return (
        (0, float(v), "")
        if isinstance(v, int | float) and not isinstance(v, bool)
        else (1, 0.0, str(v))
    )


# ------------------------------------------------------------------ figures


def _plt():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _figure_pass_rate(campaign: Campaign, groups: list[_Group], path: Path) -> None:
    plt = _plt()
    variables = campaign.vary
    ncols = min(3, len(variables))
    nrows = math.ceil(len(variables) / ncols)
    fig, axes = plt.subplots(nrows, ncols, figsize=(5.2 * ncols, 3.8 * nrows), squeeze=False)
    n_bins = campaign.report.bins
    for ax, v in zip(axes.flat, variables, strict=False):
        values = [r["values"][v.path] for r in groups[0].records]
        bins = _bins_for(v, values, n_bins)
        centres = bins.centres()
        width = np.diff(bins.edges) if bins.edges is not None else np.ones(bins.count)
        for j, g in enumerate(groups):
            k = bins.index([r["values"][v.path] for r in g.records])
            ok = np.array([_passed(r) for r in g.records])
            shift = (
                (j - (len(groups) - 1) / 2)
                * 0.08
                * (width if bins.edges is not None and not bins.log else 1.0)
            )
            xs, ys, lo, hi = [], [], [], []
            for b in range(bins.count):
                n = int(np.sum(k == b))
                if n == 0:
                    continue
                p = int(np.sum(ok[k == b]))
                w_lo, w_hi = wilson_interval(p, n)
                xs.append(centres[b] + (shift[b] if np.ndim(shift) else shift))
                ys.append(p / n)
                lo.append(max(0.0, p / n - w_lo))  # rounding can put p/n a hair outside
                hi.append(max(0.0, w_hi - p / n))
            ax.errorbar(xs, ys, yerr=[lo, hi], capsize=3, lw=1.2, ms=5, label=g.label, **_style(g))
        if bins.discrete is not None:
            ax.set_xticks(centres, [_short(x) for x in bins.discrete])
        elif bins.log:
            ax.set_xscale("log")
        if bins.edges is not None:
            for e in bins.edges:
                ax.axvline(e, color="0.9", lw=0.6, zorder=0)
        ax.set_ylim(-0.03, 1.03)
        ax.set_xlabel(v.name)
        ax.set_ylabel("pass rate")
        ax.grid(True, axis="y", alpha=0.3)
    for ax in list(axes.flat)[len(variables) :]:
        ax.set_visible(False)
    axes.flat[0].legend(fontsize=8, loc="lower left")
    n = len(groups[0].records)
    fig.suptitle(
        f"{campaign.name}: pass rate per parameter, binned, with 95 % Wilson intervals "
        f"({n} samples per strategy, the same samples for each)",
        fontsize=10,
    )
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def _short(v: Any) -> str:
    return f"{v:.3g}" if isinstance(v, float) else str(v)


def _variable_named(campaign: Campaign, name: str) -> Variable:
    return next(v for v in campaign.vary if v.name == name)


def _figure_map(campaign: Campaign, groups: list[_Group], pair: list[str], path: Path) -> None:
    plt = _plt()
    vx, vy = (_variable_named(campaign, n) for n in pair)
    metric = campaign.report.map_metric
    ncols = 2 if len(groups) == 4 else min(3, len(groups))
    nrows = math.ceil(len(groups) / ncols)
    fig, axes = plt.subplots(
        nrows, ncols, figsize=(4.6 * ncols + 1.0, 4.0 * nrows), squeeze=False, layout="constrained"
    )
    n_bins = campaign.report.bins
    xs0 = [r["values"][vx.path] for r in groups[0].records]
    ys0 = [r["values"][vy.path] for r in groups[0].records]
    bx, by = _bins_for(vx, xs0, n_bins), _bins_for(vy, ys0, n_bins)
    every = [v for g in groups for r in g.records if (v := _metric(r, metric or "")) is not None]
    scale = (min(every), max(every)) if metric is not None and every else (None, None)
    image = None
    for ax, g in zip(axes.flat, groups, strict=False):
        xv = [r["values"][vx.path] for r in g.records]
        yv = [r["values"][vy.path] for r in g.records]
        ok = np.array([_passed(r) for r in g.records])
        px, py = _plot_coords(bx, xv), _plot_coords(by, yv)
        if metric is None:
            rate = np.full((by.count, bx.count), np.nan)
            kx, ky = bx.index(xv), by.index(yv)
            for i in range(bx.count):
                for j in range(by.count):
                    sel = (kx == i) & (ky == j)
                    if sel.any():
                        rate[j, i] = ok[sel].mean()
            ex, ey = _plot_edges(bx), _plot_edges(by)
            image = ax.pcolormesh(ex, ey, rate, cmap="RdYlGn", vmin=0.0, vmax=1.0, alpha=0.75)
            ax.scatter(px[ok], py[ok], s=14, c="k", marker=".", lw=0, label="pass")
            ax.scatter(px[~ok], py[~ok], s=22, c="k", marker="x", lw=0.9, label="fail")
        elif bx.discrete is not None and by.discrete is not None:
            image = _metric_cells(ax, g, metric, (bx, by), (xv, yv), ok, scale)
        else:
            vals = np.array([np.nan if (m := _metric(r, metric)) is None else m for r in g.records])
            image = ax.scatter(px, py, c=vals, s=18, cmap="viridis", vmin=scale[0], vmax=scale[1])
            ax.scatter(
                px[~ok], py[~ok], s=40, facecolors="none", edgecolors="r", lw=0.9, label="fail"
            )
        _axis_ticks(ax, bx, "x")
        _axis_ticks(ax, by, "y")
        ax.set_xlabel(vx.name)
        ax.set_ylabel(vy.name)
        ax.set_title(f"{g.label}: {int(ok.sum())}/{len(ok)} pass", fontsize=9)
    for ax in list(axes.flat)[len(groups) :]:
        ax.set_visible(False)
    if axes.flat[0].get_legend_handles_labels()[0]:
        axes.flat[0].legend(fontsize=7, loc="upper right", framealpha=0.8)
    if image is not None:
        label = "pass rate in cell" if metric is None else metric
        fig.colorbar(image, ax=axes, shrink=0.85, label=label)
    what = (
        "binned pass rate (colour), samples (dots: pass, crosses: fail)"
        if metric is None
        else f"{metric} (colour), failures marked"
    )
    fig.suptitle(f"{campaign.name}: {vy.name} × {vx.name} — {what}", fontsize=10)
    fig.savefig(path, dpi=110, bbox_inches="tight")
    plt.close(fig)


def _plot_coords(bins: _Bins, values: list[Any]) -> np.ndarray:
    if bins.discrete is not None:
        return bins.index(values).astype(float)
    return np.asarray(values, dtype=float)


def _metric_cells(ax, g: _Group, metric: str, bins, values, ok: np.ndarray, scale):
    """A grid × grid map: each cell's mean metric as colour, written in, failures counted."""
    bx, by = bins
    kx, ky = bx.index(values[0]), by.index(values[1])
    mean = np.full((by.count, bx.count), np.nan)
    vals = np.array([np.nan if (m := _metric(r, metric)) is None else m for r in g.records])
    for i in range(bx.count):
        for j in range(by.count):
            sel = (kx == i) & (ky == j)
            finite = vals[sel][np.isfinite(vals[sel])]
            if len(finite):
                mean[j, i] = finite.mean()
            if sel.any():
                fails = int(np.sum(~ok[sel]))
                text = "—" if not len(finite) else f"{mean[j, i]:.3g}"
                text += f"\n{fails} fail" if fails else ""
                bright = scale[1] is not None and mean[j, i] > 0.5 * (scale[0] + scale[1])
                colour = "r" if fails else ("k" if bright else "w")  # legible on viridis
                ax.text(i, j, text, ha="center", va="center", fontsize=7, color=colour)
    return ax.pcolormesh(
        _plot_edges(bx), _plot_edges(by), mean, cmap="viridis", vmin=scale[0], vmax=scale[1]
    )


def _plot_edges(bins: _Bins) -> np.ndarray:
    if bins.discrete is not None:
        return np.arange(bins.count + 1) - 0.5
    return bins.edges


def _axis_ticks(ax, bins: _Bins, axis: str) -> None:
    if bins.discrete is not None:
        setter = ax.set_xticks if axis == "x" else ax.set_yticks
        setter(np.arange(bins.count), [_short(v) for v in bins.discrete])
    elif bins.log:
        (ax.set_xscale if axis == "x" else ax.set_yscale)("log")


def _figure_cdfs(campaign: Campaign, groups: list[_Group], metrics: list[str], path: Path) -> None:
    plt = _plt()
    ncols = min(3, len(metrics))
    nrows = math.ceil(len(metrics) / ncols)
    fig, axes = plt.subplots(nrows, ncols, figsize=(5.2 * ncols, 3.8 * nrows), squeeze=False)
    for ax, m in zip(axes.flat, metrics, strict=False):
        every = []
        for g in groups:
            x = np.sort([v for r in g.records if (v := _metric(r, m)) is not None])
            if len(x) == 0:
                continue
            every.append(x)
            y = np.arange(1, len(x) + 1) / len(x)
            st = _style(g)
            ax.step(
                x, y, where="post", color=st["color"], lw=1.4, label=f"{g.label} (n = {len(x)})"
            )
        if every:
            allx = np.concatenate(every)
            pos = allx[allx > 0]
            if len(pos) == len(allx) and pos.max() / pos.min() > 100:
                ax.set_xscale("log")
        ax.set_xlabel(m)
        ax.set_ylabel("fraction of runs ≤ x")
        ax.set_ylim(0, 1.02)
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=7, loc="lower right")
    for ax in list(axes.flat)[len(metrics) :]:
        ax.set_visible(False)
    fig.suptitle(
        f"{campaign.name}: distributions of key metrics per strategy (empirical CDF)", fontsize=10
    )
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def _figure_search(
    history: list[dict], metric: str, sense: str, mc_worst: float | None, path: Path
) -> None:
    plt = _plt()
    fig, ax = plt.subplots(figsize=(7.5, 3.8))
    vals = np.array([np.nan if (v := _metric(r, metric)) is None else v for r in history])
    k = np.arange(1, len(vals) + 1)
    ok = np.array([_passed(r) for r in history])
    ax.scatter(k[ok], vals[ok], s=10, c=_PASS, label="candidate (pass)")
    ax.scatter(k[~ok], vals[~ok], s=16, c=_FAIL, marker="x", label="candidate (fail)")
    filled = np.where(np.isnan(vals), -np.inf if sense == "max" else np.inf, vals)
    best = np.maximum.accumulate(filled) if sense == "max" else np.minimum.accumulate(filled)
    ax.step(
        k,
        np.where(np.isfinite(best), best, np.nan),
        where="post",
        c="k",
        lw=1.2,
        label="worst so far",
    )
    if mc_worst is not None:
        ax.axhline(mc_worst, color="tab:blue", ls="--", lw=1.0, label="worst Monte-Carlo sample")
    ax.set_xlabel("candidate (in the order differential evolution asked)")
    ax.set_ylabel(metric)
    finite = vals[np.isfinite(vals)]
    if len(finite) and finite.min() > 0 and finite.max() / finite.min() > 100:
        ax.set_yscale("log")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7)
    ax.set_title(
        f"worst-case search: {'maximising' if sense == 'max' else 'minimising'} {metric}",
        fontsize=10,
    )
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


# ------------------------------------------------------------------ the report


def _fmt(v: Any) -> str:
    if v is None:
        return "—"
    if isinstance(v, float):
        return f"{v:.4g}"
    return str(v)


def _values_text(record: dict, campaign: Campaign) -> str:
    return ", ".join(f"{v.name} = {_fmt(record['values'][v.path])}" for v in campaign.vary)


def _mcnemar_p(b: int, c: int) -> float:
    """Exact two-sided McNemar p-value of b against c discordant pairs."""
    if b + c == 0:
        return 1.0
    from scipy.stats import binomtest

    return float(binomtest(b, b + c, 0.5).pvalue)


def _write_scenario(manifest: dict, record: dict, path: Path, out_dir: Path) -> None:
    values = tuple(record["values"].items())
    raw = scenario_raw_for(
        manifest["scenario"],
        scenario_name(manifest["name"], record["id"]),
        values,
        record["plant"],
        record["strategy"],
        law_settings(manifest.get("campaign", {}), record.get("law", "")),
    )
    head = (
        f"# Run {record['id']} of campaign {manifest['name']}: "
        + ", ".join(f"{k} = {v!r}" for k, v in values)
        + f"\n# verdict {record['verdict']}, status {record['status']}"
        + (f" ({record['reason']})" if record["reason"] else "")
        + f"\n# fly it:   ftcsim run {path}\n# replay it: ftcsim campaign replay {out_dir} "
        f"{record['id']}\n"
    )
    write_text_atomic(path, head + yaml.safe_dump(raw, sort_keys=False, width=100))


def write_outputs(store: CampaignStore) -> Written:
    """Write the table, the figures, the worst cases' scenario files and ``report.md``.

    Raises
    ------
    InputError
        A ``report:`` metric that no run has.
    """
    manifest = store.manifest()
    campaign = campaign_from_raw(manifest["campaign"], Path(manifest["base_dir"]))
    records, unusable = store.scan()
    out = store.root
    written = Written()
    written.skipped += [(e.path, f"not a usable record: {e.why}") for e in unusable]
    if not records:
        return written
    paths = [v.path for v in campaign.vary]
    written.files += write_table(records, paths, out)
    groups = _groups(records)
    _check_metrics(campaign, records)
    figures = out / FIGURES
    figures.mkdir(exist_ok=True)
    lines = _header(campaign, manifest, records, len(unusable))
    lines += _pass_rate_section(groups, written)
    lines += _paired_metric_section(groups, campaign.report.metric, campaign.report.sense)
    lines += _laws_section(groups)
    lines += _diagnosis_section(campaign, groups)
    lines += margins_section(groups, lambda r: _values_text(r, campaign), figures)
    if campaign.vary:
        _figure_pass_rate(campaign, groups, figures / "pass_rate.png")
        lines += [
            "## Pass rate per varied parameter",
            "",
            "![pass rate per parameter](figures/pass_rate.png)",
            "",
        ]
    pairs = campaign.report.maps or (
        [[v.name for v in campaign.vary[:2]]] if len(campaign.vary) >= 2 else []
    )
    if pairs:
        lines += ["## Robustness maps", ""]
    for i, pair in enumerate(pairs):
        name = f"map_{i}.png"
        _figure_map(campaign, groups, pair, figures / name)
        lines += [f"![{pair[1]} × {pair[0]}](figures/{name})", ""]
    cdf = [m for m in campaign.report.cdf if any(_metric(r, m) is not None for r in records)]
    if cdf:
        _figure_cdfs(campaign, groups, cdf, figures / "cdf.png")
        lines += ["## Distributions of key metrics", "", "![CDFs](figures/cdf.png)", ""]
    lines += _worst_section(campaign, manifest, groups, out)
    lines += _search_section(campaign, manifest, groups, store, written)
    write_text_atomic(out / REPORT, "\n".join(lines) + "\n")
    written.files += [out / REPORT, figures]
    return written


def _check_metrics(campaign: Campaign, records: list[dict]) -> None:
    named = [("report.metric", campaign.report.metric)]
    if "cdf" in campaign.report.model_fields_set:  # the defaults show what the runs have
        named += [(f"report.cdf[{i}]", m) for i, m in enumerate(campaign.report.cdf)]
    if campaign.report.map_metric is not None:
        named.append(("report.map_metric", campaign.report.map_metric))
    if campaign.search is not None:
        named.append(("search.metric", campaign.search.metric))
    has_any = [r for r in records if r.get("metrics")]
    for where, m in named:
        if has_any and all(metric_value(r["metrics"], m) is None for r in has_any):
            raise InputError(f"{where}: {m!r} is a metric of none of the {len(records)} runs")


def _header(campaign: Campaign, manifest: dict, records: list[dict], unusable: int) -> list[str]:
    s = campaign.sampling
    statuses: dict[str, int] = {}
    for r in records:
        statuses[r["status"]] = statuses.get(r["status"], 0) + 1
    with_verdict = sum(isinstance(r.get("metrics", {}).get("verdict"), str) for r in records)
    if with_verdict:
        verdict_line = (
            f"Pass/fail is each run's own verdict (its scenario's criteria, in "
            f"metrics.json) for {with_verdict} of {len(records)} runs."
        )
    else:
        verdict_line = (
            "Pass means the run finished inside its scenario's envelope (status ok): "
            "no run reports a verdict of its own."
        )
    lines = [
        f"# Campaign `{campaign.name}`",
        "",
        campaign.description.strip(),
        "",
        f"Base scenario `{manifest['campaign']['scenario']}`; {len(records)} of "
        f"{manifest['runs']} runs stored"
        + (
            f" and {unusable} unusable record files, left out (running the campaign again "
            "sets them aside and flies their runs)"
            if unusable
            else ""
        )
        + f". Sampling: {s.method}, n = {s.n}, seed {s.seed}.",
        "Statuses: "
        + ", ".join(f"{k} {v}" for k, v in sorted(statuses.items()))
        + ". "
        + verdict_line,
        "",
        "| varied | distribution |",
        "|---|---|",
    ]
    for v in campaign.vary:
        d = v.dist.model_dump()
        text = (
            d.pop("dist") + " " + ", ".join(f"{k} {_fmt(x)}" for k, x in d.items() if x is not None)
        )
        lines.append(f"| `{v.path}` | {text} |")
    return [*lines, ""]


def _pass_rate_section(groups: list[_Group], written: Written) -> list[str]:
    lines = [
        "## Pass rate per strategy (the same samples for each)",
        "",
        "| strategy | runs | pass | pass rate | 95 % Wilson interval |",
        "|---|---|---|---|---|",
    ]
    for g in groups:
        n = len(g.records)
        p = sum(_passed(r) for r in g.records)
        lo, hi = wilson_interval(p, n)
        lines.append(f"| {g.label} | {n} | {p} | {p / n:.1%} | {lo:.1%} – {hi:.1%} |")
        written.summary_lines.append(
            f"{g.label}: pass {p}/{n} = {p / n:.1%} (95 % {lo:.1%} – {hi:.1%})"
        )
    lines.append("")
    lines += _failure_table(groups)
    by_plant: dict[str, list[_Group]] = {}
    for g in groups:
        by_plant.setdefault(g.plant, []).append(g)
    pairs = []
    for gs in by_plant.values():
        ref = next((g for g in gs if g.strategy == "none"), gs[0])
        pairs += [(g, ref) for g in gs if g is not ref]
    if pairs:
        lines += [
            "Paired on the same samples (common random numbers): a difference between two "
            "strategies is the samples one recovers and the other does not. p: exact McNemar test "
            "that neither is better.",
            "",
            "| strategy | against | both pass | only it passes | only the other passes | "
            "neither | McNemar p |",
            "|---|---|---|---|---|---|---|",
        ]
        for g, ref in pairs:
            both, only_a, only_b, neither = _pair_counts(g, ref)
            lines.append(
                f"| {g.label} | {ref.label} | {both} | {only_a} | {only_b} | {neither} "
                f"| {_mcnemar_p(only_a, only_b):.3g} |"
            )
        lines.append("")
    return lines


def _paired_metric_section(groups: list[_Group], metric: str, sense: str) -> list[str]:
    """Each strategy's metric against the reference's on the same samples (paired differences)."""
    by_plant: dict[str, list[_Group]] = {}
    for g in groups:
        by_plant.setdefault(g.plant, []).append(g)
    rows = []
    for gs in by_plant.values():
        ref = next((g for g in gs if g.strategy == "none"), gs[0])
        theirs = {r["sample"]: _metric(r, metric) for r in ref.records}
        for g in gs:
            if g is ref:
                continue
            pairs = [
                (v, theirs.get(r["sample"]))
                for r in g.records
                if (v := _metric(r, metric)) is not None
            ]
            d = np.array([a - b for a, b in pairs if b is not None])
            if len(d) == 0:
                continue
            better = np.sum(d < 0) if sense == "max" else np.sum(d > 0)
            rows.append(
                f"| {g.label} | {ref.label} | {len(d)} | {np.median(d):.4g} | "
                f"{np.min(d):.4g} … {np.max(d):.4g} | {int(better)} of {len(d)} |"
            )
    if not rows:
        return []
    worse = "larger" if sense == "max" else "smaller"
    return [
        f"`{metric}` on the same samples ({worse} is worse): the strategy's value minus the "
        "other's.",
        "",
        "| strategy | against | samples | median difference | range | samples where it is better |",
        "|---|---|---|---|---|---|",
        *rows,
        "",
    ]


def _pair_counts(g: _Group, ref: _Group) -> tuple[int, int, int, int]:
    """(both pass, only g, only ref, neither) over the samples both flew."""
    a = {r["sample"]: _passed(r) for r in g.records}
    b = {r["sample"]: _passed(r) for r in ref.records}
    common = sorted(set(a) & set(b))
    both = sum(a[s] and b[s] for s in common)
    only_a = sum(a[s] and not b[s] for s in common)
    only_b = sum(b[s] and not a[s] for s in common)
    return both, only_a, only_b, len(common) - both - only_a - only_b


def _paired_differences(g: _Group, ref: _Group, metric: str) -> np.ndarray:
    """The metric of g minus that of ref, sample by sample (where both have it)."""
    theirs = {r["sample"]: _metric(r, metric) for r in ref.records}
    pairs = [
        (v, theirs.get(r["sample"])) for r in g.records if (v := _metric(r, metric)) is not None
    ]
    return np.array([a - b for a, b in pairs if b is not None])


#: The metrics the across-laws section pairs (smaller is better for each).
LAW_METRICS: tuple[str, ...] = (
    "post_fault.cost_J",
    "abs(post_fault.peaks.phi_rad.value)",
    "abs(post_fault.peaks.beta_rad.value)",
)


def _laws_section(groups: list[_Group]) -> list[str]:
    """Each law arm against each other arm on the same samples: McNemar, J and the peaks."""
    by_plant: dict[str, list[_Group]] = {}
    for g in groups:
        by_plant.setdefault(g.plant, []).append(g)
    pairs = []
    for gs in by_plant.values():
        for i, g in enumerate(gs):
            for ref in gs[:i]:
                if g.law or ref.law:
                    pairs.append((g, ref))
    if not pairs:
        return []
    lines = [
        "## Across laws (the same samples for each)",
        "",
        "Every law arm (`laws:`) against every other arm flown on the same samples, the base "
        "law's strategies included: the samples only one of the two passes, with the exact "
        "McNemar p, and the paired differences of J and of the peaks (its value minus the "
        "other's: negative is better for it).",
        "",
        "| law | against | both pass | only it passes | only the other passes | neither "
        "| McNemar p |",
        "|---|---|---|---|---|---|---|",
    ]
    for g, ref in pairs:
        both, only_a, only_b, neither = _pair_counts(g, ref)
        lines.append(
            f"| {g.label} | {ref.label} | {both} | {only_a} | {only_b} | {neither} "
            f"| {_mcnemar_p(only_a, only_b):.3g} |"
        )
    lines += [
        "",
        "| law | against | metric | samples | median difference | range | samples where it is "
        "better |",
        "|---|---|---|---|---|---|---|",
    ]
    for g, ref in pairs:
        for metric in LAW_METRICS:
            d = _paired_differences(g, ref, metric)
            if len(d) == 0:
                continue
            lines.append(
                f"| {g.label} | {ref.label} | `{metric}` | {len(d)} | {np.median(d):.4g} | "
                f"{np.min(d):.4g} … {np.max(d):.4g} | {int(np.sum(d < 0))} of {len(d)} |"
            )
    return [*lines, ""]


def _diagnosis_section(campaign: Campaign, groups: list[_Group]) -> list[str]:
    """Detection, isolation and false alarms of the estimator per grid cell (when it flew).

    A run's ``diagnosis`` metrics (:func:`ftcsim.harness.evaluate.diagnosis.diagnosis_metrics`):
    detected when its first true declaration is on the faulty surface, the delay from the fault,
    the kind right,
    and every false alarm (a declaration with no fault on its surface, or before the fault) over
    the flown time.
    """
    grid = [v for v in campaign.vary if v.is_grid]
    rows = []
    for g in groups:
        runs = [r for r in g.records if isinstance(r.get("metrics", {}).get("diagnosis"), dict)]
        cells: dict[tuple, list[dict]] = {}
        for r in runs:
            key = tuple(_short(r["values"].get(v.path)) for v in grid)
            cells.setdefault(key, []).append(r)
        for key, rs in cells.items():
            diag = [r["metrics"]["diagnosis"] for r in rs]
            faulty = [d for d in diag if d.get("faults", 1)]
            hit = [d for d in faulty if d["first"].get("surface_ok")]
            delays = [d["first"]["delay_s"] for d in hit]
            kind_ok = sum(1 for d in hit if d["first"].get("kind_ok"))
            alarms = sum(d["false_alarms"] for d in diag)
            minutes = sum(float(r["metrics"].get("t_end_s") or 0.0) for r in rs) / 60.0
            decl = [d["declarations"] for d in faulty]
            delay = (
                f"{np.mean(delays):.2f} [{min(delays):.2f}, {max(delays):.2f}]" if delays else "—"
            )
            rows.append(
                f"| {g.label} | {' · '.join(key)} | {len(rs)} | "
                f"{f'{len(hit)}/{len(faulty)}' if faulty else '—'} | {delay} | "
                f"{f'{kind_ok}/{len(hit)}' if hit else '—'} | "
                f"{f'{np.mean(decl):.1f}' if decl else '—'} | {alarms} in {minutes:.1f} min |"
            )
    if not rows:
        return []
    names = " · ".join(v.name for v in grid) or "all"
    return [
        "## Diagnosis from the measurements",
        "",
        "Per cell: runs with a fault detected on the right surface, the delay of the first such "
        "declaration (mean [min, max]), the kind right, declarations per faulty run, and false "
        "alarms (no fault on the surface, or before the fault) over the flown time.",
        "",
        f"| strategy | {names} | runs | detected | delay (s) | kind right | declarations "
        "| false alarms |",
        "|---|---|---|---|---|---|---|---|",
        *rows,
        "",
    ]


def _failed_criteria(record: dict) -> list[str]:
    """What a failed run failed: its verdict's criteria, or its status when it has no verdict."""
    failed = record.get("metrics", {}).get("failed_criteria")
    if isinstance(failed, list) and failed:
        return [str(f) for f in failed]
    return [f"status {record['status']}"] if record["status"] != "ok" else ["verdict fail"]


def _failure_table(groups: list[_Group]) -> list[str]:
    """How many runs of each strategy failed each criterion (a run may fail several)."""
    counts: dict[str, dict[str, int]] = {}
    for g in groups:
        for r in g.records:
            if not _passed(r):
                for c in _failed_criteria(r):
                    counts.setdefault(c, {}).setdefault(g.label, 0)
                    counts[c][g.label] += 1
    if not counts:
        return []
    labels = [g.label for g in groups]
    lines = [
        "Why runs fail (runs failing each criterion; a run may fail several):",
        "",
        "| criterion | " + " | ".join(labels) + " |",
        "|---|" + "---|" * len(labels),
    ]
    for c in sorted(counts):
        lines.append(f"| `{c}` | " + " | ".join(str(counts[c].get(k, 0)) for k in labels) + " |")
    return [*lines, ""]


def _worst_section(
    campaign: Campaign, manifest: dict, groups: list[_Group], out: Path
) -> list[str]:
    rep = campaign.report
    if rep.worst == 0:
        return []
    lines = [
        f"## Worst runs by `{rep.metric}` ({'largest' if rep.sense == 'max' else 'smallest'} "
        "first)",
        "",
        "Each has its scenario file in `worst/`: `ftcsim run worst/ID.yaml` flies it, "
        f"`ftcsim campaign replay {out} ID` re-runs the record and checks it bit for bit.",
        "",
    ]
    (out / WORST).mkdir(exist_ok=True)
    for g in groups:
        ranked = sorted(
            (r for r in g.records if _metric(r, rep.metric) is not None),
            key=lambda r: -_metric(r, rep.metric) if rep.sense == "max" else _metric(r, rep.metric),
        )[: rep.worst]
        if not ranked:
            continue
        lines += [
            f"**{g.label}**",
            "",
            f"| id | {rep.metric} | verdict | values | reasons |",
            "|---|---|---|---|---|",
        ]
        for r in ranked:
            _write_scenario(manifest, r, out / WORST / f"{r['id']}.yaml", out)
            reasons = "; ".join(r["reasons"]) or "—"
            lines.append(
                f"| [`{r['id']}`](worst/{r['id']}.yaml) | {_fmt(_metric(r, rep.metric))} "
                f"| {r['verdict']} | {_values_text(r, campaign)} | {reasons} |"
            )
        lines.append("")
    return lines


def _search_section(
    campaign: Campaign, manifest: dict, groups: list[_Group], store: CampaignStore, written: Written
) -> list[str]:
    s = campaign.search
    folder = store.root / "search"
    if s is None or not (folder / "history.json").is_file():
        return []
    try:
        history = json.loads((folder / "history.json").read_text(encoding="utf-8"))
        order, best_id = list(history["order"]), history["best"]
    except (OSError, UnicodeDecodeError, ValueError, TypeError, KeyError) as exc:
        written.skipped.append((folder / "history.json", f"not a readable search history ({exc})"))
        return []
    found, unusable = store.scan(folder / "records")
    written.skipped += [(e.path, f"not a usable record: {e.why}") for e in unusable]
    records = {r["id"]: r for r in found}
    ordered = [records[i] for i in order if i in records]
    if best_id not in records:
        return [
            "## Worst-case search",
            "",
            f"Not shown: the record of its worst case `{best_id}` is missing or unusable; running "
            "the campaign again flies it again.",
            "",
        ]
    best = records[best_id]
    g = next(
        (g for g in groups if g.strategy == best["strategy"] and g.plant == best["plant"]), None
    )
    mc = [r for r in (g.records if g else []) if _metric(r, s.metric) is not None]
    mc_worst = None
    if mc:
        pick = max if s.sense == "max" else min
        mc_worst = pick(mc, key=lambda r: _metric(r, s.metric))
    _figure_search(
        ordered,
        s.metric,
        s.sense,
        _metric(mc_worst, s.metric) if mc_worst else None,
        store.root / FIGURES / "search.png",
    )
    _write_scenario(manifest, best, folder / "worst.yaml", store.root)
    label = best["strategy"] if g is None else g.label
    lines = [
        f"## Worst-case search ({label})",
        "",
        f"Differential evolution {'maximising' if s.sense == 'max' else 'minimising'} "
        f"`{s.metric}` over the bounds of every varied parameter: {len(order)} "
        f"candidates (budget {s.budget}, {population_size(s.popsize, len(campaign.vary))} a "
        "generation, "
        f"seed {s.seed}). The worst found is in `search/worst.yaml`; replay it with "
        f"`ftcsim campaign replay {store.root} {best['id']}`.",
        "",
        f"| | id | {s.metric} | verdict | values |",
        "|---|---|---|---|---|",
        f"| search | `{best['id']}` | {_fmt(_metric(best, s.metric))} | {best['verdict']} | "
        f"{_values_text(best, campaign)} |",
    ]
    if mc_worst is not None:
        lines.append(
            f"| Monte-Carlo | `{mc_worst['id']}` | {_fmt(_metric(mc_worst, s.metric))} | "
            f"{mc_worst['verdict']} | {_values_text(mc_worst, campaign)} |"
        )
    lines += ["", "![search](figures/search.png)", ""]
    written.summary_lines.append(
        f"search: worst {best['id']} {s.metric} = {_fmt(_metric(best, s.metric))}"
        + (f" (Monte-Carlo worst {_fmt(_metric(mc_worst, s.metric))})" if mc_worst else "")
    )
    return lines
