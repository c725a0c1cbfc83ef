#!/usr/bin/python3
"""Check that artifacts/README.md documents the HDF5 files of a run exactly.

usage: check_artifact_docs.py RUN_DIR [README]

For each file kind (metrics.h5, rollouts.h5, train.h5, checkpoint.h5, archive.h5) the README's
section lists every object by full path (`/a/b` group or dataset, `/a@x` attribute, `/t.c`
table column; `<mode>`, `<i>`, `<net>` stand for any name). Every object of every such file
under RUN_DIR must match a row of its section, and every row that is not optional (its meaning
says "only" or "absent") must be in every file of its kind. Each numeric value of
metrics.h5, train.h5 and archive.h5, and each numeric root attribute of rollouts.h5, must
carry units equal to its row's `units` cell ("-" is "") and a non-empty description (x.units
and x.description beside an attribute x, units and description on a dataset, arrays of them
on a table). Prints each mismatch and exits 1 when there is one.
"""
import os
import re
import sys

import h5py

KINDS = ("metrics.h5", "rollouts.h5", "train.h5", "checkpoint.h5", "archive.h5")
STAMP = ("/@format", "/@format_version", "/@code_version", "/@created_utc")
TABLE_ATTR = re.compile(r"CLASS|VERSION|TITLE|NROWS|FIELD_\d+_(NAME|FILL)")
OPTIONAL = re.compile(r"\b(only|absent)\b", re.IGNORECASE)
NUMERIC = re.compile(r"(f4|f8|i4|i8|bool)\b")
DESCRIBED = ("metrics.h5", "train.h5", "archive.h5")
DOC_ATTRS = ("units", "description")
PLACEHOLDER = re.compile(r"<(mode|i|net)>")


def documented(readme):
    """{kind: [(path pattern text, regex, optional)]} from the README's file sections."""
    sections, kind = {}, None
    for line in open(readme, encoding="utf-8"):
        heading = re.match(r"### `([a-z]+\.h5)`", line)
        if heading:
            kind = heading.group(1)
            sections[kind] = []
            continue
        if line.startswith("### ") or line.startswith("## "):
            kind = None
            continue
        row = re.match(r"\| `(/[^`]*)` \| ([^|]*) \| ([^|]*) \|(.*)\|\s*$", line)
        if kind and row:
            path, dtype, units, meaning = row.groups()
            parts = [re.escape(p) for p in PLACEHOLDER.split(path)[::2]]
            regex = re.compile("[^/@]+".join(parts) + "$")
            described = NUMERIC.match(dtype.strip()) and (
                kind in DESCRIBED or (kind == "rollouts.h5" and path.startswith("/@")))
            sections[kind].append((path, regex, bool(OPTIONAL.search(meaning)),
                                   units.strip().replace("-", "") if described else None))
    return sections


def text(v):
    return v.decode() if isinstance(v, bytes) else str(v)


def objects(filename):
    """every group, dataset, attribute and table column of a file, as README paths, with the
    (units, description) the file gives it (None when it gives none)."""
    found = {}
    with h5py.File(filename, "r") as f:
        def attrs(path, obj, table, dataset):
            names = set(obj.attrs)
            for name in names:
                if table and TABLE_ATTR.fullmatch(name):
                    continue
                if name.endswith(".units") or name.endswith(".description"):
                    continue
                if dataset and name in DOC_ATTRS:
                    continue
                doc = None
                if name + ".units" in names:
                    doc = (text(obj.attrs[name + ".units"]),
                           text(obj.attrs.get(name + ".description", "")))
                found[("/" if path == "/" else path) + "@" + name] = doc

        attrs("/", f, False, False)

        def visit(name, obj):
            path = "/" + name
            dataset = isinstance(obj, h5py.Dataset)
            table = dataset and obj.dtype.names is not None
            found[path] = None
            if dataset and not table and "units" in obj.attrs:
                found[path] = (text(obj.attrs["units"]), text(obj.attrs.get("description", "")))
            if table:
                units = [text(u) for u in obj.attrs.get("units", [])]
                descriptions = [text(d) for d in obj.attrs.get("description", [])]
                for i, field in enumerate(obj.dtype.names):
                    found[path + "." + field] = (
                        (units[i], descriptions[i] if i < len(descriptions) else "")
                        if i < len(units) else None)
            attrs(path, obj, table, dataset)

        f.visititems(visit)
    return {p: d for p, d in found.items() if p not in STAMP}


def main():
    if len(sys.argv) not in (2, 3):
        sys.exit(__doc__)
    run = sys.argv[1]
    readme = sys.argv[2] if len(sys.argv) == 3 else os.path.join(
        os.path.dirname(os.path.abspath(__file__)), "..", "artifacts", "README.md")
    sections = documented(readme)
    problems, checked = [], {}
    for root, _, files in os.walk(run):
        for kind in KINDS:
            if kind not in files:
                continue
            filename = os.path.join(root, kind)
            rows = sections.get(kind)
            if rows is None:
                problems.append(f"{readme}: no section for {kind}")
                continue
            checked[kind] = checked.get(kind, 0) + 1
            present = objects(filename)
            for path, doc in present.items():
                row = next((r for r in rows if r[1].match(path)), None)
                if row is None:
                    problems.append(f"{filename}: {path} is not documented in {readme}")
                elif row[3] is not None and doc is None:
                    problems.append(f"{filename}: {path} has no units and description")
                elif row[3] is not None and (doc[0] != row[3] or not doc[1]):
                    problems.append(f"{filename}: {path} has units '{doc[0]}' and description "
                                    f"'{doc[1]}'; {readme} says units '{row[3] or '-'}'")
            for path_text, regex, optional, _ in rows:
                if not optional and not any(regex.match(p) for p in present):
                    problems.append(f"{filename}: has no {path_text} ({readme} documents it)")
    for kind in KINDS:
        if kind not in checked:
            problems.append(f"{run}: no {kind} to check")
    for p in problems:
        print(p)
    print(", ".join(f"{n} {k}" for k, n in sorted(checked.items())) + " checked: " +
          (f"{len(problems)} problem(s)" if problems else "the README matches"))
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
