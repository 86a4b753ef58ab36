#!/usr/bin/python3
"""The committed sweep.csv of a study (results/reproduction/<study>/sweep.csv) against a sweep folder on
this machine, for points finished on another machine whose run folders are not here (run before their
records were kept, see state.sh):

  committed_rows.py defer COMMITTED_CSV POINTS_DIR   prints the names of the points finished in
                                                     COMMITTED_CSV that have no folder in POINTS_DIR, one
                                                     per line (run.sh runs them after the others: --defer)
  committed_rows.py merge NEW_CSV COMMITTED_CSV      writes COMMITTED_CSV anew from NEW_CSV, keeping the
                                                     committed row of every point that NEW_CSV does not
                                                     have finished and COMMITTED_CSV has (columns: NEW_CSV's,
                                                     then any only COMMITTED_CSV has); prints what it kept

Exit status 0, or 2 on bad arguments or unreadable files.
"""
import csv
import os
import sys


def read(path):
    with open(path, newline="") as f:
        r = csv.reader(f)
        head = next(r, None)
        if not head or "point" not in head or "status" not in head:
            raise ValueError(f"{path}:1: not a sweep.csv (no point and status columns)")
        return head, [dict(zip(head, row)) for row in r if len(row) == len(head)]


def main(argv):
    if len(argv) != 4 or argv[1] not in ("defer", "merge"):
        print("usage: committed_rows.py defer COMMITTED_CSV POINTS_DIR | merge NEW_CSV COMMITTED_CSV", file=sys.stderr)
        return 2
    mode, a, b = argv[1:]
    try:
        if mode == "defer":
            if not os.path.isfile(a):
                return 0  # nothing committed
            _, rows = read(a)
            for r in rows:
                if r["status"] == "finished" and not os.path.isdir(os.path.join(b, r["point"])):
                    print(r["point"])
            return 0
        new_head, new = read(a)
        if not os.path.isfile(b):
            old_head, old = [], []
        else:
            old_head, old = read(b)
    except OSError as e:
        print(f"committed_rows.py: {e.filename}: {e.strerror}", file=sys.stderr)
        return 2
    except ValueError as e:
        print(f"committed_rows.py: {e}", file=sys.stderr)
        return 2
    done = {r["point"]: r for r in old if r["status"] == "finished"}
    head = new_head + [h for h in old_head if h not in new_head]
    out, kept = [], []
    for r in new:
        if r["status"] != "finished" and r["point"] in done:
            r = done[r["point"]]
            kept.append(r["point"])
        out.append([r.get(h, "") for h in head])
    tmp = b + ".tmp"
    with open(tmp, "w", newline="") as f:
        w = csv.writer(f, lineterminator="\n")
        w.writerow(head)
        w.writerows(out)
    os.replace(tmp, b)
    if kept:
        print(f"{b}: kept the committed rows of {len(kept)} point(s) finished on another machine: {' '.join(kept)}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
