#!/usr/bin/python3
"""Check that a dataset folder is one Minari's HDF5 loader reads (lemca export --minari).

usage: check_minari.py ROOT DATASET_ID [--rollouts ROLLOUTS_H5]

Minari is not packaged for Debian, so this checks the layout its loader reads (minari 0.5:
minari.load_dataset, MinariStorage.read, HDF5Storage.get_episodes, MinariDataset):
ROOT/DATASET_ID/data/metadata.json with dataset_id, minari_version, data_format "hdf5",
total_episodes, total_steps, the observation and action spaces as serialized Box spaces and an
optional env_spec that gymnasium's EnvSpec.from_json accepts; ROOT/DATASET_ID/data/
main_data.hdf5 with exactly the groups episode_0 .. episode_{N-1}, each with attrs id and
total_steps (and an integer seed when present), observations (T+1, *obs shape), actions
(T, *action shape) inside the action box, rewards (T), terminations and truncations (T, bool)
that end the episode on its last step and only there, and infos datasets of T+1 rows.
With --rollouts, each episode must equal the lemca evaluation it came from: its rewards,
flags, modes and privileged states, its actions clamped into the box, and its observations
where rollouts.h5 kept them. Prints each problem and exits 1 when there is one.
"""
import json
import math
import os
import re
import sys

import h5py
import numpy as np

# minari/__init__.py supported_dataset_versions; minari_dataset.py DATASET_ID_RE (its parser
# requires the version); gymnasium registration.py ENV_ID_RE and EnvSpec's init fields.
SUPPORTED = {"0.4.0", "0.4.1", "0.4.2", "0.4.3", "0.5.0", "0.5.1", "0.5.2", "0.5.3"}
DATASET_ID = re.compile(r"^(?:[-_\w][-_\w/]*[-_\w]+/)?[-_\w]+?-v\d+$")
ENV_ID = re.compile(r"^(?:[\w:.-]+/)?[\w:.-]+?(?:-v\d+)?$")
ENV_SPEC_FIELDS = {"id", "entry_point", "reward_threshold", "nondeterministic",
                   "max_episode_steps", "order_enforce", "disable_env_checker", "kwargs",
                   "additional_wrappers", "vector_entry_point"}


class Problems:
    def __init__(self):
        self.lines = []

    def add(self, where, what):
        self.lines.append(f"{where}: {what}")


def box_space(text, where, problems):
    """minari.serialization.deserialize_space for a Box: (shape, dtype, low, high)."""
    if not isinstance(text, str):
        problems.add(where, "is not a serialized space (a JSON string)")
        return None
    try:
        space = json.loads(text)
    except ValueError as e:
        problems.add(where, f"is not JSON: {e}")
        return None
    if space.get("type") != "Box":
        problems.add(where, f"type {space.get('type')!r}: only Box spaces are checked")
        return None
    try:
        shape = tuple(int(n) for n in space["shape"])
        dtype = np.dtype(space["dtype"])
        low = np.array(space["low"], dtype=dtype).reshape(shape)
        high = np.array(space["high"], dtype=dtype).reshape(shape)
    except (KeyError, TypeError, ValueError) as e:
        problems.add(where, f"is not a Box gymnasium can build: {e!r}")
        return None
    if np.isnan(low).any() or np.isnan(high).any() or (low > high).any():
        problems.add(where, "has NaN bounds or low > high")
    return shape, dtype, low, high


def check_env_spec(text, where, problems):
    """gymnasium EnvSpec.from_json, after minari's gymnasium 1.0 compatibility edits."""
    if not isinstance(text, str):
        problems.add(where, "is not a JSON string")
        return
    text = (text.replace('"order_enforce": true,', "")
            .replace('"apply_api_compatibility": false,', "")
            .replace('"autoreset": false, ', ""))
    try:
        spec = json.loads(text)
    except ValueError as e:
        problems.add(where, f"is not JSON: {e}")
        return
    if not isinstance(spec, dict):
        problems.add(where, "is not a JSON object")
        return
    wrappers = spec.pop("additional_wrappers", None)
    if not isinstance(wrappers, list) or any(
            not isinstance(w, dict) or set(w) != {"name", "entry_point", "kwargs"}
            for w in wrappers):
        problems.add(where, "additional_wrappers is not a list of {name, entry_point, kwargs}")
    unknown = set(spec) - ENV_SPEC_FIELDS
    if unknown:
        problems.add(where, f"fields EnvSpec does not take: {sorted(unknown)}")
    if not isinstance(spec.get("id"), str) or not ENV_ID.match(spec["id"]):
        problems.add(where, f"id {spec.get('id')!r} is not a gymnasium environment id")
    if not isinstance(spec.get("kwargs", {}), dict):
        problems.add(where, "kwargs is not an object")


def check_metadata(data, dataset_id, problems):
    path = os.path.join(data, "metadata.json")
    if not os.path.isfile(path):
        problems.add(data, "no metadata.json (minari: No data found in data path)")
        return None
    try:
        with open(path) as f:
            meta = json.load(f)
    except ValueError as e:
        problems.add(path, f"is not JSON: {e}")
        return None
    if meta.get("dataset_id") != dataset_id:
        problems.add(path, f"dataset_id {meta.get('dataset_id')!r}, expected {dataset_id!r}")
    if not isinstance(meta.get("dataset_id"), str) or not DATASET_ID.match(meta["dataset_id"]):
        problems.add(path, f"dataset_id {meta.get('dataset_id')!r} is malformed")
    if meta.get("minari_version") not in SUPPORTED:
        problems.add(path, f"minari_version {meta.get('minari_version')!r} is not supported")
    if meta.get("data_format") != "hdf5":
        problems.add(path, f"data_format {meta.get('data_format')!r}, expected 'hdf5'")
    for key in ("total_episodes", "total_steps"):
        if type(meta.get(key)) is not int or meta[key] < 0:
            problems.add(path, f"{key} {meta.get(key)!r} is not a count")
    if "jpeg_encoding" in meta and not isinstance(meta["jpeg_encoding"], bool):
        problems.add(path, "jpeg_encoding is not a boolean")
    spaces = {}
    for key in ("observation_space", "action_space"):
        if key not in meta:
            problems.add(path, f"no {key} (minari would need a gymnasium env to build it)")
        else:
            spaces[key] = box_space(meta[key], f"{path}: {key}", problems)
    if "env_spec" in meta:
        check_env_spec(meta["env_spec"], f"{path}: env_spec", problems)
    return meta, spaces


def in_box(values, space):
    _, _, low, high = space
    return bool(np.all(np.isfinite(values) | np.isinf(low) | np.isinf(high)) and
                np.all(values >= low) and np.all(values <= high))


def check_episode(group, k, spaces, problems):
    where = f"{group.file.filename}: /episode_{k}"
    for name in ("observations", "actions", "rewards", "terminations", "truncations"):
        if not isinstance(group.get(name), h5py.Dataset):
            problems.add(where, f"has no {name} dataset")
            return 0
    rewards = group["rewards"][()]
    t = rewards.shape[0] if rewards.ndim == 1 else -1
    if t < 1:
        problems.add(where, f"rewards of shape {rewards.shape}, expected (T,) with T >= 1")
        return 0
    if group.attrs.get("id") != k:
        problems.add(where, f"attr id {group.attrs.get('id')!r}, expected {k}")
    if group.attrs.get("total_steps") != t:
        problems.add(where, f"attr total_steps {group.attrs.get('total_steps')!r}, T = {t}")
    if "seed" in group.attrs:
        seed = group.attrs["seed"]
        if not isinstance(seed, (int, np.integer)) or int(seed) < 0:
            problems.add(where, f"attr seed {seed!r} is not a non-negative integer")
    obs_space, act_space = spaces.get("observation_space"), spaces.get("action_space")
    for name, space, rows in (("observations", obs_space, t + 1), ("actions", act_space, t)):
        values = group[name][()]
        if space is None:
            continue
        shape, dtype = space[0], space[1]
        if values.shape != (rows,) + shape:
            problems.add(where, f"{name} of shape {values.shape}, expected {(rows,) + shape}")
        elif values.dtype != dtype:
            problems.add(where, f"{name} of dtype {values.dtype}, the space's is {dtype}")
        elif not in_box(values, space):
            problems.add(where, f"{name} outside the {name[:-1]} space (or NaN)")
    for name in ("terminations", "truncations"):
        flags = group[name][()]
        if flags.dtype != np.bool_ or flags.shape != (t,):
            problems.add(where, f"{name} of {flags.dtype} {flags.shape}, expected bool ({t},)")
            return t
    ended = group["terminations"][()] | group["truncations"][()]
    if not ended[-1] or ended[:-1].any():
        problems.add(where, "does not end on its last step and only there")
    infos = group.get("infos")
    if infos is not None:
        def visit(name, obj):
            if isinstance(obj, h5py.Dataset) and obj.shape[:1] != (t + 1,):
                problems.add(where, f"infos/{name} of shape {obj.shape}, expected T+1 = "
                             f"{t + 1} rows")
        infos.visititems(visit)
    return t


def compare_rollouts(main, rollouts, problems):
    """each exported episode against the lemca evaluation it came from."""
    with h5py.File(rollouts, "r") as r:
        for k in range(len(main)):
            g, e = main[f"episode_{k}"], r.get(f"episode_{k}")
            where = f"{main.filename}: /episode_{k}"
            if e is None:
                problems.add(where, f"{rollouts} has no episode_{k}")
                continue
            t = e["rewards"].shape[0]
            same = {
                "rewards": np.array_equal(g["rewards"][()], e["rewards"][()]),
                "return": g.attrs.get("return") == e.attrs["return"],
                "terminations": np.array_equal(g["terminations"][()], e["terminations"][()]),
                "truncations": np.array_equal(g["truncations"][()], e["truncations"][()]),
                "actions": np.array_equal(g["actions"][()],
                                          np.clip(e["actions"][()], -1.0, 1.0)),
                "infos/mode": np.array_equal(g["infos/mode"][:t], e["modes"][()]),
                "infos/privileged": np.array_equal(g["infos/privileged"][:t],
                                                   e["privileged"][()]),
            }
            if "observations" in e:
                same["observations"] = np.array_equal(g["observations"][:t],
                                                      e["observations"][()])
            for name, ok in same.items():
                if not ok:
                    problems.add(where, f"{name} differs from {rollouts}")


def main(argv):
    args = argv[1:]
    rollouts = None
    if "--rollouts" in args:
        i = args.index("--rollouts")
        rollouts = args[i + 1] if i + 1 < len(args) else None
        del args[i:i + 2]
    if len(args) != 2 or (rollouts is None and "--rollouts" in argv):
        print(__doc__.strip().splitlines()[2], file=sys.stderr)
        return 2
    root, dataset_id = args
    problems = Problems()
    data = os.path.join(root, dataset_id, "data")
    if not os.path.isdir(data):
        problems.add(data, "does not exist (minari: Dataset not found locally)")
    else:
        checked = check_metadata(data, dataset_id, problems)
        path = os.path.join(data, "main_data.hdf5")
        if not os.path.isfile(path):
            problems.add(data, "no main_data.hdf5 (minari: No data found in data path)")
        elif checked is not None:
            meta, spaces = checked
            with h5py.File(path, "r") as main_file:
                n = meta.get("total_episodes") if type(meta.get("total_episodes")) is int else 0
                names = set(main_file.keys())
                expected = {f"episode_{k}" for k in range(n)}
                for name in sorted(expected - names):
                    problems.add(path, f"has no /{name} (total_episodes = {n})")
                for name in sorted(names - expected):
                    problems.add(path, f"/{name} is not one of episode_0 .. episode_{n - 1}")
                steps = 0
                for k in range(n):
                    if f"episode_{k}" in names:
                        steps += check_episode(main_file[f"episode_{k}"], k, spaces, problems)
                if not problems.lines and steps != meta.get("total_steps"):
                    problems.add(path, f"the episodes hold {steps} steps, metadata.json says "
                                 f"total_steps = {meta.get('total_steps')}")
                if rollouts is not None and not problems.lines:
                    compare_rollouts(main_file, rollouts, problems)
                if not problems.lines:
                    print(f"{dataset_id}: ok, {n} episodes, {steps} steps"
                          + (f", equal to {rollouts}" if rollouts else ""))
    for line in problems.lines:
        print(line)
    return 1 if problems.lines else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
