#!/usr/bin/python3
"""Check that artifacts/README.md documents the HDF5 files of a run exactly.

usage: check_artifact_docs.py RUN_DIR [README]

For each file kind (metrics.h5, rollouts.h5, train.h5, checkpoint.h5, archive.h5) the README's
section lists every object by full path (`/a/b` group or dataset, `/a@x` attribute, `/t.c`
table column; `<mode>`, `<i>`, `<net>` stand for any name). Every object of every such file
under RUN_DIR must match a row of its section, and every row that is not optional (its meaning
says "only" or "absent") must be in every file of its kind. Prints each mismatch and exits 1
when there is one.
"""
import os
import re
import sys

import h5py

KINDS = ("metrics.h5", "rollouts.h5", "train.h5", "checkpoint.h5", "archive.h5")
STAMP = ("/@format", "/@format_version", "/@code_version", "/@created_utc")
TABLE_ATTR = re.compile(r"CLASS|VERSION|TITLE|NROWS|FIELD_\d+_(NAME|FILL)")
OPTIONAL = re.compile(r"\b(only|absent)\b", re.IGNORECASE)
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
        row = re.match(r"\| `(/[^`]*)` \|(.*)\|\s*$", line)
        if kind and row:
            path, rest = row.group(1), row.group(2)
            parts = [re.escape(p) for p in PLACEHOLDER.split(path)[::2]]
            regex = re.compile("[^/@]+".join(parts) + "$")
            meaning = rest.split("|")[-1]
            sections[kind].append((path, regex, bool(OPTIONAL.search(meaning))))
    return sections


def objects(filename):
    """every group, dataset, attribute and table column of a file, as README paths."""
    found = []
    with h5py.File(filename, "r") as f:
        def attrs(path, obj, table):
            for name in obj.attrs:
                if table and TABLE_ATTR.fullmatch(name):
                    continue
                found.append(("/" if path == "/" else path) + "@" + name)

        attrs("/", f, False)

        def visit(name, obj):
            path = "/" + name
            found.append(path)
            table = isinstance(obj, h5py.Dataset) and obj.dtype.names is not None
            if table:
                found.extend(path + "." + field for field in obj.dtype.names)
            attrs(path, obj, table)

        f.visititems(visit)
    return [p for p in found if p not in STAMP]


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
            for path in present:
                if not any(regex.match(path) for _, regex, _ in rows):
                    problems.append(f"{filename}: {path} is not documented in {readme}")
            for text, regex, optional in rows:
                if not optional and not any(regex.match(p) for p in present):
                    problems.append(f"{filename}: has no {text} ({readme} documents it)")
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
