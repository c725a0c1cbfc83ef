#!/usr/bin/python3
"""Writes the 25 clutter-nav seed monoliths into tasks/clutter-nav/seeds/.

The paper's monolith sweep is a grid of 768 configurations (appendix clutter-nav,
"Experimental Setup"). Every configuration is priced by the task's cost model, the grid is
sorted by (cost, grid index), and the seeds are taken at the sorted positions
round(k * 767 / 24), k = 0..24: evenly spaced cost quantiles, cheapest and dearest included.
tests/tasks/clutter_nav_test.cc recomputes the same choice in C++ and checks these files.

usage: /usr/bin/python3 scripts/make_nav_seeds.py [--check]
"""
import itertools
import math
import pathlib
import sys

ROOT = pathlib.Path(__file__).resolve().parent.parent
SEEDS = ROOT / "tasks" / "clutter-nav" / "seeds"
R_REF, A_REF, F_REF = 2.0, 0.5 * 10.0**2 * (math.pi / 3.0), 256.0 * 1.0 * 2.0
W_S, W_C, W_P = 1.0, 0.5, 1.0
NUM_SEEDS = 25


def cost(c):
    sensor = (c["R0"] / R_REF) ** 2
    coverage = 0.5 * c["max_range"] ** 2 * c["fov"] / A_REF
    compute = c["n_samples"] * c["n_iters"] * c["horizon"] / F_REF
    return (W_S * sensor + W_C * coverage + W_P * compute) / c["period"]


def grid():
    # nesting order of the paper's list: n_iters outermost, period innermost.
    axes = [("n_iters", [1, 3, 5]), ("R0", [2.0, 8.0, 10.0, 50.0]), ("max_range", [10.0, 15.0]),
            ("n_samples", [256, 1024]), ("fov", [math.pi / 3.0, 2.0 * math.pi]),
            ("horizon", [2.0, 5.0]), ("period", [1, 4, 8, 10])]
    names = [name for name, _ in axes]
    return [dict(zip(names, values)) for values in itertools.product(*[v for _, v in axes])]


def fov_text(fov):
    return "pi/3" if abs(fov - math.pi / 3.0) < 1e-12 else "2*pi"


def seed_yaml(k, position, index, c, total):
    label = (f"R0 {c['R0']:g}, max_range {c['max_range']:g}, fov {fov_text(c['fov'])}, "
             f"n_samples {c['n_samples']}, n_iters {c['n_iters']}, horizon {c['horizon']:g}, "
             f"period {c['period']}")
    return (
        f"# clutter-nav seed monolith {k:02d} of {NUM_SEEDS} (written by scripts/make_nav_seeds.py).\n"
        f"# grid index {index} (0-based) of the paper's 768-configuration sweep; sorted position {position} of {total - 1}\n"
        f"# (cost quantile {position / (total - 1):.3f}); per-step cost {cost(c):.6f}.\n"
        f"# {label}\n"
        f"task: clutter-nav\n"
        f"name: monolith-q{k:02d}\n"
        f"rationale: |\n"
        f"  Monolith seed: one Radar + MPPI configuration throughout ({label}).\n"
        f"modes:\n"
        f"  monolith:\n"
        f"    sensors:\n"
        f"      - {{type: Radar, R0: {c['R0']:g}, max_range: {c['max_range']:g}, fov: {c['fov']!r}}}\n"
        f"    planner: {{n_samples: {c['n_samples']}, n_iters: {c['n_iters']}, "
        f"horizon: {c['horizon']:g}, period: {c['period']}}}\n"
        f"transitions: []\n"
        f"initial:\n"
        f"  - {{mode: monolith}}\n")


def main():
    configs = grid()
    order = sorted(range(len(configs)), key=lambda i: (cost(configs[i]), i))
    last = len(configs) - 1
    files = {}
    for k in range(NUM_SEEDS):
        position = int(math.floor(k * last / (NUM_SEEDS - 1) + 0.5))
        index = order[position]
        name = f"q{k:02d}_cost{cost(configs[index]):.4g}.yaml"
        files[name] = seed_yaml(k, position, index, configs[index], len(configs))
    if "--check" in sys.argv:
        existing = {p.name: p.read_text() for p in SEEDS.glob("*.yaml")}
        if existing != files:
            sys.exit(f"{SEEDS}: seed files differ from the computed choice; rerun without --check")
        print(f"{SEEDS}: {len(files)} seed files match")
        return
    SEEDS.mkdir(parents=True, exist_ok=True)
    for old in SEEDS.glob("*.yaml"):
        old.unlink()
    for name, text in files.items():
        (SEEDS / name).write_text(text)
    print(f"wrote {len(files)} seeds to {SEEDS}")


if __name__ == "__main__":
    main()
