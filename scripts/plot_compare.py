#!/usr/bin/python3
"""Plots of a lemca comparison page: reads compare.json, writes PNGs beside it.

ablation.png: 1/R of the best feasible design vs generation per GA variant (seeds faint,
median bold). bo.png: 1/R of the best feasible vs evaluations per BO-MSC template, the GA
runs' best as a band. A plot whose runs are absent is not drawn.

usage: /usr/bin/python3 scripts/plot_compare.py OUT/compare.json OUT
(Debian's python3-matplotlib; lemca report RUN1 RUN2 ... calls this.)
"""
import json
import statistics
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.ticker import MaxNLocator  # noqa: E402


def values(curve):
    """a curve with None (nothing feasible yet) as NaN, so matplotlib leaves a gap."""
    return [float("nan") if v is None else v for v in curve]


def median(column):
    known = [v for v in column if v is not None]
    return statistics.median(known) if known else float("nan")


def cost_structures(runs):
    """the runs' cost structure for an axis label ("CostlyGPS", or "CostlyGPS / CheapGPS")."""
    names = []
    for r in runs:
        if r.get("cost_structure", "?") not in names:
            names.append(r.get("cost_structure", "?"))
    return " / ".join(names)


def plane(runs, out):
    if not any(r["designs"] for r in runs):
        return
    fig, ax = plt.subplots(figsize=(7.5, 5))
    seeds = {}
    for r in runs:
        if r["kind"] == "ga":
            for d in r["designs"]:
                if d["generation"] == 0:
                    seeds[d["id"]] = d
    frontier, best_j = [], float("-inf")
    for d in sorted(seeds.values(), key=lambda d: (d["R"], -d["J"])):
        if d["J"] > best_j:
            frontier.append(d)
            best_j = d["J"]
    if frontier:
        ax.step([d["R"] for d in frontier], [d["J"] for d in frontier], where="post",
                color="0.5", lw=1, ls="--", label="monolith frontier (GA seeds)")
        ax.scatter([d["R"] for d in seeds.values()], [d["J"] for d in seeds.values()],
                   marker="s", c="0.45", s=30, zorder=3)
    # one colour per run (tab20 past ten runs), labelled with its folder and search
    cmap = plt.get_cmap("tab10" if len(runs) <= 10 else "tab20")
    for i, r in enumerate(runs):
        color = cmap(i % cmap.N)
        ds = [d for d in r["designs"] if r["kind"] == "bo" or d["generation"] > 0]
        label = r["name"] if r["name"] == r["label"] else "%s (%s)" % (r["name"], r["label"])
        ax.scatter([d["R"] for d in ds], [d["J"] for d in ds], color=color, s=16, alpha=0.6,
                   label=label)
        ret = [d for d in r["designs"] if d["id"] == r["returned"]]
        if ret:
            ax.scatter([ret[0]["R"]], [ret[0]["J"]], marker="*", s=200, color=color,
                       edgecolors="k", linewidths=0.6, zorder=5)
    ax.axhline(runs[0]["target"], color="tab:red", lw=1, label="target J = %g" % runs[0]["target"])
    ax.set_xlabel("R: resource cost per step (%s)" % cost_structures(runs))
    ax.set_ylabel("J: performance")
    ax.set_title("performance-resource plane (stars: returned designs)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="best")
    fig.tight_layout()
    fig.savefig(out + "/plane.png", dpi=110)
    plt.close(fig)


def ablation(runs, out):
    ga = [r for r in runs if r["kind"] == "ga"]
    if not ga:
        return
    fig, ax = plt.subplots(figsize=(7, 4.2))
    labels = sorted({r["label"] for r in ga})
    for i, label in enumerate(labels):
        color = "C%d" % i
        group = [r["inv_R_per_generation"] for r in ga if r["label"] == label]
        for curve in group:
            ax.plot(range(len(curve)), values(curve), color=color, alpha=0.25, lw=1)
        length = max(len(c) for c in group)
        med = [median([c[g] for c in group if g < len(c)]) for g in range(length)]
        ax.plot(range(length), med, color=color, lw=2.4,
                label="%s (%d seeds)" % (label, len(group)))
    ax.xaxis.set_major_locator(MaxNLocator(integer=True))
    ax.set_xlabel("generation")
    ax.set_ylabel("1 / R of the best feasible design (%s)" % cost_structures(ga), fontsize=9)
    ax.set_title("search variants (target J = %g)" % ga[0]["target"])
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out + "/ablation.png", dpi=110)
    plt.close(fig)


def bo(runs, out):
    bos = [r for r in runs if r["kind"] == "bo"]
    if not bos:
        return
    fig, ax = plt.subplots(figsize=(7, 4.2))
    ga = [r["inv_R_per_evaluation"] for r in runs if r["kind"] == "ga"]
    if ga:
        length = max(len(c) for c in ga)
        lo, hi = [], []
        for i in range(length):
            column = [c[i] for c in ga if i < len(c) and c[i] is not None]
            lo.append(min(column) if column else float("nan"))
            hi.append(max(column) if column else float("nan"))
        runs_word = "run" if len(ga) == 1 else "runs"
        ax.fill_between(range(1, length + 1), lo, hi, color="0.6", alpha=0.35, step="post",
                        label="GA best (%d %s, min to max)" % (len(ga), runs_word))
        for curve in ga:  # the band's edges (one run: a line)
            ax.step(range(1, len(curve) + 1), values(curve), where="post", color="0.45", lw=0.8)
    for i, r in enumerate(bos):
        curve = r["inv_R_per_evaluation"]
        # "BO-MSC T1", and the run folder only when it is not the template's name
        label = r["label"]
        if not label.endswith(r["name"]):
            label += " (%s)" % r["name"]
        ax.step(range(1, len(curve) + 1), values(curve), where="post", color="C%d" % i, lw=2,
                label=label)
    ax.set_xlabel("evaluations")
    ax.set_ylabel("1 / R of the best feasible design (%s)" % cost_structures(runs), fontsize=9)
    ax.set_title("BO-MSC (target J = %g)" % bos[0]["target"])
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out + "/bo.png", dpi=110)
    plt.close(fig)


def main():
    with open(sys.argv[1]) as f:
        data = json.load(f)
    plane(data["runs"], sys.argv[2])
    ablation(data["runs"], sys.argv[2])
    bo(data["runs"], sys.argv[2])


if __name__ == "__main__":
    main()
