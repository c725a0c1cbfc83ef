#!/usr/bin/python3
"""Draws clutter-nav episodes of a rollouts.h5, one PNG per episode.

usage: /usr/bin/python3 scripts/plot_nav_episode.py DESIGN_DIR/rollouts.h5 OUT_DIR [EPISODE ...]
Reads clutter-nav's own lemca-nav-rollouts files (nav::WriteNavArtifacts: with obstacle
tracks for the first episodes) and the generic lemca-rollouts of `lemca evaluate` (the path
from the privileged state, no obstacles). Without episode numbers it draws every episode with
obstacle tracks (lemca-nav-rollouts) or the first five (lemca-rollouts). Each PNG shows the
plane, the static obstacles, the moving ones (track and last position), the robot's path
coloured by mode with its collision steps marked, the start and the goal.
(Debian's python3-h5py and python3-matplotlib.)
"""
import os
import sys

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.patches import Circle  # noqa: E402

HALF_WIDTH = 15.0  # m
AGENT_RADIUS = 0.5  # m
GOAL_TOLERANCE = 0.25  # m


def names(attr):
    return [n.decode() if isinstance(n, bytes) else str(n) for n in attr]


def generic_episode(g):
    """(pose, collided, goal, success, steps, collision steps) of a lemca-rollouts episode."""
    import numpy as np
    priv = g["privileged"][()]  # x y cos sin goal_dist goal_bearing steps collision_steps
    pose = np.stack([priv[:, 0], priv[:, 1], np.arctan2(priv[:, 3], priv[:, 2])], axis=1)
    heading = pose[0, 2] + priv[0, 5]
    goal = pose[0, :2] + priv[0, 4] * np.array([np.cos(heading), np.sin(heading)])
    collided = np.zeros(len(priv), dtype=bool)
    collided[:-1] = np.diff(priv[:, 7]) > 0
    return (pose, collided, goal, g.attrs["return"] > 0, int(g.attrs["total_steps"]),
            int(priv[-1, 7]))


def draw(f, index, out_dir):
    g = f["episode_%d" % index]
    modes = g["modes"][()]
    if "pose" in g:
        pose = g["pose"][()]
        collided = g["collided"][()].astype(bool)
        goal = g["goal"][()]
        success, steps, collisions = (g.attrs["success"], g.attrs["steps"],
                                      g.attrs["collision_steps"])
    else:
        pose, collided, goal, success, steps, collisions = generic_episode(g)
    mode_names = names(f.attrs["mode_names"])
    fig, ax = plt.subplots(figsize=(7, 7))
    ax.set_xlim(-HALF_WIDTH, HALF_WIDTH)
    ax.set_ylim(-HALF_WIDTH, HALF_WIDTH)
    ax.set_aspect("equal")
    if "obstacles" in g:
        obstacles = g["obstacles"][()]  # (T, M, 3)
        dynamic = g["dynamic"][()].astype(bool)
        for m in range(obstacles.shape[1]):
            x, y, r = obstacles[-1, m]
            colour = "tab:orange" if dynamic[m] else "0.45"
            ax.add_patch(Circle((x, y), r, color=colour, alpha=0.5, lw=0))
            if dynamic[m]:
                ax.plot(obstacles[:, m, 0], obstacles[:, m, 1], color=colour, lw=0.8, alpha=0.7)
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for k, name in enumerate(mode_names):
        sel = modes == k
        if sel.any():
            ax.scatter(pose[sel, 0], pose[sel, 1], s=4, color=colours[k % len(colours)],
                       label="mode %s" % name)
    if collided.any():
        # collided[t] is the state after step t, i.e. pose t + 1.
        hits = [t + 1 for t in range(len(collided) - 1) if collided[t]]
        if hits:
            ax.scatter(pose[hits, 0], pose[hits, 1], s=30, marker="x", color="red",
                       label="in collision")
    ax.add_patch(Circle(pose[0, :2], AGENT_RADIUS, fill=False, color="black"))
    ax.add_patch(Circle(goal, GOAL_TOLERANCE, color="green"))
    ax.set_title("episode %d: %s in %d steps, %d collision steps" % (
        index, "success" if success else "failure", steps, collisions))
    ax.legend(loc="upper right", fontsize=8)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    path = os.path.join(out_dir, "episode_%d.png" % index)
    fig.savefig(path, dpi=100, bbox_inches="tight")
    plt.close(fig)
    return path


def main(argv):
    if len(argv) < 3:
        sys.exit(__doc__)
    rollouts, out_dir = argv[1], argv[2]
    os.makedirs(out_dir, exist_ok=True)
    with h5py.File(rollouts, "r") as f:
        fmt = f.attrs.get("format")
        fmt = fmt.decode() if isinstance(fmt, bytes) else fmt
        if fmt not in ("lemca-nav-rollouts", "lemca-rollouts"):
            sys.exit("%s: not a rollouts file (format %r)" % (rollouts, fmt))
        if fmt == "lemca-rollouts" and names([f.attrs["task"]])[0] != "clutter-nav":
            sys.exit("%s: rollouts of another task than clutter-nav" % rollouts)
        if len(argv) > 3:
            episodes = [int(a) for a in argv[3:]]
        elif fmt == "lemca-nav-rollouts":
            episodes = sorted(int(k.split("_")[1]) for k in f if "obstacles" in f[k])
        else:
            episodes = sorted(int(k.split("_")[1]) for k in f if k.startswith("episode_"))[:5]
        for index in episodes:
            if "episode_%d" % index not in f:
                sys.exit("%s: no episode %d" % (rollouts, index))
            print(draw(f, index, out_dir))


if __name__ == "__main__":
    main(sys.argv)
