#!/usr/bin/python3
"""Plots of a lemca run report: reads the report's data.json, writes PNGs beside it.

usage: /usr/bin/python3 scripts/plot_report.py REPORT_DIR/data.json REPORT_DIR
(Debian's python3-matplotlib; lemca report calls this.)

plane.png (J against R, R on a log axis when it spans more than 4 times), best.png (best per
generation), best_so_far.png (best after each evaluation), learning.png and, when the train
logs have CPU-seconds, learning_cpu.png (J of each training evaluation per design and seed),
occupancy.png, genealogy.png, and sweep.png with a clutter-nav sweep.
"""
import json
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.ticker import MaxNLocator  # noqa: E402


def rank_key(d, target):
    return (max(target - d["J"], 0.0), d["R"])


def r_scale(ax, values, axis="x"):
    """A log R axis when the positive values span more than 4 times (symlog when some are
    0: a design that pays nothing); linear otherwise. Returns the label suffix."""
    positive = [v for v in values if v > 0]
    if len(positive) < 2 or max(positive) <= 4 * min(positive):
        return ""
    set_scale = ax.set_xscale if axis == "x" else ax.set_yscale
    if len(positive) < len(values):
        set_scale("symlog", linthresh=min(positive))
        return ", symlog: linear below %.3g" % min(positive)
    set_scale("log")
    return ", log scale"


def plane(data, out):
    target = data["target"]
    ok = [d for d in data["designs"] if d["status"] == "ok"]
    # a BO-MSC run has no seeds: every candidate is coloured by its round.
    bo = data.get("bo", False)
    seeds = [] if bo else [d for d in ok if d["generation"] == 0]
    others = ok if bo else [d for d in ok if d["generation"] > 0]
    fig, ax = plt.subplots(figsize=(7.5, 5))
    # the monolith frontier: seeds that no cheaper seed beats on J.
    frontier, best_j = [], float("-inf")
    for d in sorted(seeds, key=lambda d: (d["R"], -d["J"])):
        if d["J"] > best_j:
            frontier.append(d)
            best_j = d["J"]
    if frontier:
        ax.step([d["R"] for d in frontier], [d["J"] for d in frontier], where="post",
                color="0.5", lw=1, ls="--", label="monolith frontier")
    if seeds:
        ax.scatter([d["R"] for d in seeds], [d["J"] for d in seeds], marker="s", c="0.45",
                   s=36, label="seeds (gen 0)", zorder=3)
    last = max([d["generation"] for d in ok] + [1])
    if others:
        first = 0 if bo else 1
        sc = ax.scatter([d["R"] for d in others], [d["J"] for d in others],
                        c=[d["generation"] for d in others], cmap="viridis", vmin=first - 0.5,
                        vmax=last + 0.5, s=40, edgecolors="k", linewidths=0.4, zorder=4)
        fig.colorbar(sc, ax=ax, label="BO round" if bo else "generation",
                     ticks=range(first, last + 1))
    ax.axhline(target, color="tab:red", lw=1, label="target J = %g" % target)
    if ok:
        best = min(ok, key=lambda d: rank_key(d, target))
        ax.scatter([best["R"]], [best["J"]], marker="*", s=220, c="tab:red", zorder=5,
                   label="returned: " + best["id"])
    suffix = r_scale(ax, [d["R"] for d in ok])
    ax.set_xlabel("R: resource cost per step (%s%s)" % (data["cost_structure"], suffix))
    ax.set_ylabel("J: performance")
    ax.set_title("%s: performance-resource plane" % data["task"])
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="best")
    fig.tight_layout()
    fig.savefig(out + "/plane.png", dpi=110)
    plt.close(fig)


def best_per_generation(data, out):
    rows = data["best_per_generation"]
    fig, ax = plt.subplots(figsize=(6.5, 3.6))
    gens = [r["generation"] for r in rows if r.get("R") is not None]
    ax.plot(gens, [r["R"] for r in rows if r.get("R") is not None], "o-", color="tab:blue")
    for r in rows:
        if r.get("R") is not None:
            ax.annotate(r["id"], (r["generation"], r["R"]), fontsize=7, xytext=(3, 3),
                        textcoords="offset points")
    ax.set_xticks(gens)
    ax.set_xlabel("generation")
    suffix = r_scale(ax, [r["R"] for r in rows if r.get("R") is not None], "y")
    ax.set_ylabel("R per step of the best design so far" + suffix, fontsize=9)
    ax.set_title("best design per generation (feasible first)")
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(out + "/best.png", dpi=110)
    plt.close(fig)


def best_so_far(data, out):
    """J and R of the best design (feasible first, then cheapest) after each evaluation."""
    rows = [r for r in data.get("best_so_far", []) if r.get("R") is not None]
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(6.5, 5), sharex=True)
    xs = [r["evaluation"] for r in rows]
    top.step(xs, [r["J"] for r in rows], where="post", color="tab:blue")
    top.axhline(data["target"], color="tab:red", lw=1, label="target J = %g" % data["target"])
    top.set_ylabel("J of the best so far")
    top.legend(fontsize=8, loc="lower right")
    bottom.step(xs, [r["R"] for r in rows], where="post", color="tab:green")
    feasible = [r for r in rows if r["feasible"]]
    bottom.scatter([r["evaluation"] for r in feasible], [r["R"] for r in feasible], s=10,
                   color="tab:green", label="feasible")
    suffix = r_scale(bottom, [r["R"] for r in rows], "y")
    bottom.set_ylabel("R per step" + suffix, fontsize=9)
    bottom.set_xlabel("designs evaluated (generation, then plan order)")
    bottom.xaxis.set_major_locator(MaxNLocator(integer=True))
    for ax in (top, bottom):
        ax.grid(alpha=0.3)
    top.set_title("best design so far, after each evaluation")
    fig.tight_layout()
    fig.savefig(out + "/best_so_far.png", dpi=110)
    plt.close(fig)


def learning(data, out, x, filename, xlabel, panels=24):
    """J of each training evaluation against x (env_steps or cpu_s): one panel per design,
    best first, one line per training seed."""
    target = data["target"]
    trained = [d for d in data["designs"] if d.get("curves") and all(x in c for c in d["curves"])]
    trained.sort(key=lambda d: rank_key(d, target))
    shown = trained[:panels]
    cols = min(4, max(len(shown), 1))
    rows = (len(shown) + cols - 1) // cols or 1
    fig, axes = plt.subplots(rows, cols, figsize=(3.2 * cols, 2.5 * rows + 0.6), squeeze=False,
                             sharey=True)
    for ax in axes.flat[len(shown):]:
        ax.axis("off")
    for ax, d in zip(axes.flat, shown):
        for i, c in enumerate(d["curves"]):
            ax.plot(c[x], c["J_eval"], color="C%d" % (i % 10), lw=1, marker=".", ms=3,
                    label="seed %d" % c["seed"])
        ax.axhline(target, color="tab:red", lw=0.8)
        ax.set_title("%s (gen %d)" % (d["id"], d["generation"]), fontsize=8)
        ax.tick_params(labelsize=7)
        ax.grid(alpha=0.3)
        if len(d["curves"]) > 1:
            ax.legend(fontsize=6, loc="lower right")
    for ax in axes[-1]:
        ax.set_xlabel(xlabel, fontsize=8)
    for ax in axes[:, 0]:
        ax.set_ylabel("J (training evaluation)", fontsize=8)
    more = "" if len(trained) <= panels else " (best %d of %d designs)" % (panels, len(trained))
    fig.suptitle("learning curves%s; red: target J = %g" % (more, target), fontsize=10)
    fig.tight_layout()
    fig.savefig(out + "/" + filename, dpi=100)
    plt.close(fig)


def occupancy(data, out):
    target = data["target"]
    ok = sorted([d for d in data["designs"] if d["status"] == "ok" and d["occupancy"]],
                key=lambda d: rank_key(d, target))[:12]
    fig, ax = plt.subplots(figsize=(7.5, 0.45 * max(len(ok), 1) + 1.2))
    cmap = plt.get_cmap("tab10")
    names = []
    for i, d in enumerate(ok):
        left = 0.0
        for name, frac in zip(d["mode_names"], d["occupancy"]):
            if name not in names:
                names.append(name)
            ax.barh(i, frac, left=left, color=cmap(names.index(name) % 10), edgecolor="w")
            if frac > 0.08:
                ax.text(left + frac / 2, i, name, ha="center", va="center", fontsize=7)
            left += frac
    ax.set_yticks(range(len(ok)))
    ax.set_yticklabels([d["id"] for d in ok], fontsize=8)
    ax.invert_yaxis()
    ax.set_xlim(0, 1)
    ax.set_xlabel("fraction of steps in each mode")
    ax.set_title("mode occupancy (best designs first)")
    fig.tight_layout()
    fig.savefig(out + "/occupancy.png", dpi=110)
    plt.close(fig)


def genealogy(data, out):
    designs = data["designs"]
    by_gen = {}
    for d in designs:
        by_gen.setdefault(d["generation"], []).append(d)
    pos = {}
    for g, ds in by_gen.items():
        for i, d in enumerate(ds):
            pos[(g, d["id"])] = (g, i - (len(ds) - 1) / 2.0)
    width = max(by_gen.keys() or [0]) + 1
    height = max([len(v) for v in by_gen.values()] + [1])
    fig, ax = plt.subplots(figsize=(2.2 * width + 2, 0.42 * height + 1.5))
    for d in designs:
        parent = (d.get("parent_generation", -1), d.get("parent", ""))
        if parent in pos:
            (x0, y0), (x1, y1) = pos[parent], pos[(d["generation"], d["id"])]
            ax.annotate("", xy=(x1, y1), xytext=(x0, y0),
                        arrowprops=dict(arrowstyle="->", color="0.5", lw=0.8))
    colors = {"ok": "tab:blue", "invalid": "tab:orange", "failed": "tab:red", "pending": "0.7"}
    for d in designs:
        x, y = pos[(d["generation"], d["id"])]
        c = colors.get(d["status"], "0.7")
        if d["status"] == "ok" and d["feasible"]:
            c = "tab:green"
        ax.scatter([x], [y], c=c, s=50, zorder=3)
        label = d["id"] + ("" if d["status"] != "ok" else "  J %.0f R %.3g" % (d["J"], d["R"]))
        ax.text(x + 0.06, y, label, fontsize=7, va="center")
    ax.set_xticks(sorted(by_gen.keys()))
    ax.set_xlabel("generation")
    ax.set_yticks([])
    ax.set_xlim(-0.3, width - 0.2 + 0.9)
    ax.set_title("genealogy (parent -> offspring; green feasible, blue infeasible, "
                 "orange invalid, red failed)", fontsize=9)
    fig.tight_layout()
    fig.savefig(out + "/genealogy.png", dpi=110)
    plt.close(fig)


def sweep(data, out):
    """The dense monolith sweep in (1/cpt90, R per step), its frontier, the run's designs."""
    sw = data["sweep"]
    by_id = {r["id"]: r for r in sw["rows"]}
    fig, ax = plt.subplots(figsize=(7.5, 5))
    ok = [r for r in sw["rows"] if r["success_rate"] >= sw["success_bar"]]
    low = [r for r in sw["rows"] if r["success_rate"] < sw["success_bar"]]
    ax.scatter([r["inv_cpt90"] for r in low], [r["R"] for r in low], s=10, c="0.8",
               label="sweep, success < %g" % sw["success_bar"], zorder=2)
    ax.scatter([r["inv_cpt90"] for r in ok], [r["R"] for r in ok], s=12, c="0.35",
               label="sweep, success >= %g (%d of %d)" % (sw["success_bar"], len(ok),
                                                          len(sw["rows"])), zorder=2)
    front = [by_id[i] for i in sw["frontier"]]
    if front:
        ax.step([r["inv_cpt90"] for r in front], [r["R"] for r in front], where="pre",
                color="k", lw=1.2, label="Pareto frontier", zorder=3)
    designs = sw["designs"]
    if designs:
        last = max([d["generation"] for d in designs] + [1])
        sc = ax.scatter([d["inv_cpt90"] for d in designs], [d["R"] for d in designs],
                        c=[d["generation"] for d in designs], cmap="viridis", vmin=-0.5,
                        vmax=last + 0.5, s=46, marker="D", edgecolors="k", linewidths=0.5,
                        zorder=4, label="designs of this run")
        fig.colorbar(sc, ax=ax, label="generation", ticks=range(0, last + 1))
    ax.axvline(sw["target"], color="tab:red", lw=1, label="target 1/cpt90 = %g" % sw["target"])
    # 1/cpt90 spans 1 (a collision every step) to 1000 (the cap: no collision in 90 %).
    ax.set_xscale("log")
    ax.set_xlabel("1/cpt90 (higher is safer; 1000 = no collision in >= 90 % of episodes)")
    ax.set_ylabel("R: resource cost per step")
    ax.set_title("dense monolith sweep: %s" % sw["dir"].rstrip("/").split("/")[-1])
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="best")
    fig.tight_layout()
    fig.savefig(out + "/sweep.png", dpi=110)
    plt.close(fig)


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    with open(sys.argv[1]) as f:
        data = json.load(f)
    out = sys.argv[2]
    plane(data, out)
    best_per_generation(data, out)
    best_so_far(data, out)
    designs = data["designs"]
    if any(d.get("curves") for d in designs):
        learning(data, out, "env_steps", "learning.png", "environment steps")
    if any("cpu_s" in c for d in designs for c in d.get("curves", [])):
        learning(data, out, "cpu_s", "learning_cpu.png", "CPU-seconds of training")
    occupancy(data, out)
    genealogy(data, out)
    if "sweep" in data:
        sweep(data, out)


if __name__ == "__main__":
    main()
