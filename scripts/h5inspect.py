#!/usr/bin/python3
"""Print the tree of a lemca HDF5 file (groups, datasets, tables, attributes) and its /summary.

usage: /usr/bin/python3 scripts/h5inspect.py FILE [--rows N] [--all] [--no-attrs]

Runs with Debian's python3-h5py (call /usr/bin/python3: another python3 on PATH may lack it).
Long runs of sibling groups such as episode_0 .. episode_999 are folded after the first two
unless --all is given; tables print their first N rows (default 5).
"""
import argparse
import re
import sys

try:
    import h5py
    import numpy as np
except ImportError as e:  # pragma: no cover - depends on the machine
    sys.exit(f"h5inspect: {e}; install python3-h5py and run with /usr/bin/python3")

FOLD_AFTER = 2


def fmt_value(v):
    """A short, readable rendering of an attribute value."""
    if isinstance(v, bytes):
        v = v.decode("utf-8", "replace")
    if isinstance(v, str):
        text = v if len(v) <= 70 else v[:67] + "..."
        return repr(text) if "\n" not in v else repr(text) + f" ({v.count(chr(10))} lines)"
    if isinstance(v, np.ndarray):
        items = [x.decode("utf-8", "replace") if isinstance(x, bytes) else x for x in v.tolist()]
        text = repr(items)
        return text if len(text) <= 90 else text[:87] + "..."
    if isinstance(v, (np.floating, float)):
        return f"{float(v):.6g}"
    return repr(v.item() if hasattr(v, "item") else v)


def is_table(ds):
    return ds.dtype.names is not None and ds.ndim == 1


def dtype_text(dt):
    if dt == np.bool_:
        return "bool"
    if h5py.check_string_dtype(dt) is not None:
        return "str"
    return dt.str.lstrip("<>|=")


def print_attrs(obj, indent, show):
    if not show:
        return
    for name in sorted(obj.attrs):
        if is_table_marker(obj, name):
            continue
        print(f"{indent}@{name} = {fmt_value(obj.attrs[name])}")


def is_table_marker(obj, name):
    """pytables bookkeeping attributes of a table (CLASS, VERSION, FIELD_i_NAME...)."""
    return isinstance(obj, h5py.Dataset) and is_table(obj) and (
        name in ("CLASS", "VERSION", "TITLE", "NROWS") or re.match(r"FIELD_\d+_", name))


def print_table(ds, indent, rows):
    fields = ", ".join(f"{n} {dtype_text(ds.dtype[n])}" for n in ds.dtype.names)
    print(f"{indent}table, {ds.shape[0]} rows: {fields}")
    if rows <= 0 or ds.shape[0] == 0:
        return
    data = ds[: min(rows, ds.shape[0])]
    # every cell in full (ids and statuses are never cut): a column is as wide as its widest.
    text = []
    for rec in data:
        cells = {}
        for n in ds.dtype.names:
            v = rec[n]
            if isinstance(v, bytes):
                v = v.decode("utf-8", "replace")
            elif isinstance(v, (np.floating, float)):
                v = f"{float(v):.5g}"
            cells[n] = str(v)
        text.append(cells)
    widths = {n: max([len(n), 10] + [len(c[n]) for c in text]) for n in ds.dtype.names}
    print(indent + "  " + " ".join(n.rjust(widths[n]) for n in ds.dtype.names))
    for cells in text:
        print(indent + "  " + " ".join(cells[n].rjust(widths[n]) for n in ds.dtype.names))
    if ds.shape[0] > rows:
        print(f"{indent}  ... {ds.shape[0] - rows} more rows")


def fold_key(name):
    """episode_12 -> ('episode_', 12); names without a number are not folded."""
    m = re.fullmatch(r"(.*?)(\d+)", name)
    return (m.group(1), int(m.group(2))) if m else (name, None)


def walk(group, indent, args):
    names = sorted(group.keys(), key=lambda n: (fold_key(n)[0], fold_key(n)[1] or -1, n))
    seen = {}
    for name in names:
        prefix, number = fold_key(name)
        if number is not None and not args.all:
            seen[prefix] = seen.get(prefix, 0) + 1
            if seen[prefix] == FOLD_AFTER + 1:
                rest = sum(1 for n in names if fold_key(n)[0] == prefix and fold_key(n)[1] is not None)
                print(f"{indent}... {rest - FOLD_AFTER} more {prefix}* (use --all)")
            if seen[prefix] > FOLD_AFTER:
                continue
        obj = group[name]
        if isinstance(obj, h5py.Group):
            print(f"{indent}{name}/")
            print_attrs(obj, indent + "  ", args.attrs)
            walk(obj, indent + "  ", args)
        elif is_table(obj):
            print(f"{indent}{name}")
            print_table(obj, indent + "  ", args.rows)
            print_attrs(obj, indent + "  ", args.attrs)
        else:
            shape = "(" + ", ".join(str(d) for d in obj.shape) + ("," if obj.ndim == 1 else "") + ")"
            print(f"{indent}{name}  {shape} {dtype_text(obj.dtype)}")
            print_attrs(obj, indent + "  ", args.attrs)


def print_summary(f):
    if "summary" not in f or not isinstance(f["summary"], h5py.Group):
        return
    s = f["summary"]
    print("\nsummary:")
    for name in sorted(s.attrs):
        print(f"  {name:20s} {fmt_value(s.attrs[name])}")
    if "mode_occupancy" in s:
        occ = s["mode_occupancy"]
        names = [n.decode() if isinstance(n, bytes) else n for n in occ.attrs.get("mode_names", [])]
        print("  mode occupancy:")
        for n, v in zip(names, occ[:]):
            print(f"    {n:18s} {v:.4f}")


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("file")
    p.add_argument("--rows", type=int, default=5, help="table rows to print (default 5)")
    p.add_argument("--all", action="store_true", help="do not fold numbered siblings")
    p.add_argument("--no-attrs", dest="attrs", action="store_false", help="hide attributes")
    args = p.parse_args()
    try:
        f = h5py.File(args.file, "r")
    except OSError as e:
        sys.exit(f"h5inspect: {args.file}: cannot open: {e}")
    with f:
        fmt = f.attrs.get("format", "?")
        ver = f.attrs.get("format_version", "?")
        print(f"{args.file}  [{fmt_value(fmt)} version {ver}]")
        print("/")
        print_attrs(f, "  ", args.attrs)
        walk(f, "  ", args)
        print_summary(f)


if __name__ == "__main__":
    main()
