#!/usr/bin/env bash
# Small, committable states of a sweep's runs, so that a long sweep can be continued on another machine.
#
#   tools/studies/reproduction/state.sh save SWEEP_DIR STATE_DIR [--lean|--record]   # run folders -> states
#   tools/studies/reproduction/state.sh restore STATE_DIR SWEEP_DIR   # states -> run folders (new ones only)
#
# A point's state is what `slagdem restart` needs to continue it exactly: case.resolved.yaml, its newest
# checkpoint (particles, contact histories, impacts, output schedule) and energy.csv (gzip); for a point
# that the sweep (sweep.json) counts finished also summary.json, final_state.csv and wall_impacts.csv
# (gzip), which `analyze` reads — and so for a point whose summary.json is of its newest checkpoint.
# The VTK frames are left out (the restored folder lists the frames it has). After `restore`, run the
# sweep command again: it resumes every point from its checkpoint. --lean: a finished point's state has no
# checkpoint (the sweep keeps it as finished and analyses its final state; it cannot be continued past its
# end): for the full case, whose checkpoints are 12 MB. --record: a finished point's state is its record,
# about 0.2 MB: case.resolved.yaml, summary.json, energy.csv (gzip) and its analyses (analysis/ and, where
# there is one, analysis_t100/: analysis.json and metrics.csv), no checkpoint and no final state; the
# sweep keeps it as finished with that analysis, which stays current while the run and the analysis
# options are as they were (a reading study's points, 150 of them, whose runs end at t/t* = 150). A
# point that is a run of another sweep adopted by --reuse (its case.resolved.yaml names that run) is
# not recorded: it is copied in again from that sweep (run.sh restores seed_spread's records first);
# unless it went on beyond that run's end (another number of steps than that run's record), which the
# record, holding no checkpoint, cannot give again.
set -euo pipefail
usage() { echo "usage: $0 save SWEEP_DIR STATE_DIR [--lean|--record] | restore STATE_DIR SWEEP_DIR" >&2; exit 2; }
[ $# -eq 3 ] || { [ $# -eq 4 ] && [ "$1" = save ] && { [ "$4" = --lean ] || [ "$4" = --record ]; }; } || usage
mode=$1 from=$2 to=$3 lean=${4:-}
case "$mode" in
  save)
    [ -d "$from/points" ] || { echo "$0: $from/points: no such folder (not a sweep folder)" >&2; exit 2; }
    mkdir -p "$to"
    for p in "$from"/points/*/; do
      p=${p%/}; name=$(basename "$p")
      [ -d "$p" ] || continue  # (no points yet)
      [ -f "$p/case.resolved.yaml" ] || { echo "state: $name: not a run folder, skipped"; continue; }
      status=$(/usr/bin/python3 -c 'import json,sys
try:
    print(next(q["status"] for q in json.load(open(sys.argv[1]))["points"] if q["name"] == sys.argv[2]))
except Exception:
    print("")' "$from/sweep.json" "$name")
      # a run of another sweep adopted as this point (--reuse: its case names that run): not recorded
      # twice, the sweep copies it in again from that sweep's own record
      run_name=$(sed -n 's/^name: *"\{0,1\}\([^"]*\)"\{0,1\} *$/\1/p' "$p/case.resolved.yaml" | head -1)
      if [ "$lean" = --record ] && [ -n "$run_name" ] && [ "$run_name" != "$name" ]; then
        # (a copy continued beyond that run's end, e.g. to an end in s rather than in t*, is its own
        # run: recorded, since the other sweep's record has no checkpoint to continue it from)
        same=0
        for src in "$(dirname "$to")"/*/"$run_name"/summary.json; do
          [ -f "$src" ] && /usr/bin/python3 -c 'import json,sys
a, b = (json.load(open(f)) for f in sys.argv[1:3])
sys.exit(0 if a.get("steps") == b.get("steps") else 1)' "$src" "$p/summary.json" && same=1
        done
        if [ $same -eq 1 ]; then
          rm -rf "${to:?}/$name"
          echo "state: $name: a copy of the run $run_name of another sweep, not recorded"
          continue
        fi
      fi
      if [ "$lean" = --record ] && [ "$status" = finished ] && [ -f "$p/summary.json" ] &&
         [ -f "$p/analysis/analysis.json" ] && [ -f "$p/analysis/metrics.csv" ]; then
        # a finished point's record: what the sweep keeps it by and the report reads
        if [ -f "$to/$name/summary.json" ] && [ ! -d "$to/$name/checkpoints" ] &&
           cmp -s "$p/summary.json" "$to/$name/summary.json" && cmp -s "$p/analysis/metrics.csv" "$to/$name/analysis/metrics.csv"; then
          continue  # recorded already (unchanged: the same summary and analysis)
        fi
        tmp="$to/.$name.tmp"; rm -rf "$tmp"; mkdir -p "$tmp"
        cp "$p/case.resolved.yaml" "$p/summary.json" "$tmp/"
        gzip -9 -n -c "$p/energy.csv" > "$tmp/energy.csv.gz"
        for a in analysis analysis_t100; do
          if [ -f "$p/$a/analysis.json" ] && [ -f "$p/$a/metrics.csv" ]; then
            mkdir -p "$tmp/$a"; cp "$p/$a/analysis.json" "$p/$a/metrics.csv" "$tmp/$a/"
          fi
        done
        rm -rf "${to:?}/$name"; mv "$tmp" "$to/$name"
        echo "state: $name: finished, its record ($(du -sh "$to/$name" | cut -f1))"
        continue
      fi
      ck=$(ls "$p"/checkpoints/*.ckpt 2>/dev/null | sort | tail -1 || true)
      [ -n "$ck" ] || { echo "state: $name: no checkpoint yet, skipped"; continue; }
      tmp="$to/.$name.tmp"; rm -rf "$tmp"; mkdir -p "$tmp/checkpoints"
      cp "$p/case.resolved.yaml" "$tmp/"
      cp "$ck" "$tmp/checkpoints/"
      gzip -9 -n -c "$p/energy.csv" > "$tmp/energy.csv.gz"
      # a point the sweep counts finished keeps what `analyze` reads; an unfinished one only what continues it
      # (or a point whose summary is of its newest checkpoint: it ended there, e.g. after a stopped sweep)
      at_end=$(/usr/bin/python3 -c 'import json,re,sys
try:
    print(int(json.load(open(sys.argv[1]))["steps"]) == int(re.search(r"step-0*([0-9]+)[.]ckpt$", sys.argv[2]).group(1)))
except Exception:
    print(False)' "$p/summary.json" "$ck")
      if [ -f "$p/summary.json" ] && { [ "$status" = finished ] || [ "$at_end" = True ]; }; then
        cp "$p/summary.json" "$tmp/"
        for f in final_state.csv wall_impacts.csv; do [ -f "$p/$f" ] && gzip -9 -n -c "$p/$f" > "$tmp/$f.gz"; done
        [ "$lean" = --lean ] && [ "$status" = finished ] && rm -f "$tmp"/checkpoints/*.ckpt
      fi
      rm -rf "${to:?}/$name"; mv "$tmp" "$to/$name"
      kept=$(basename "$ck"); ls "$to/$name"/checkpoints/*.ckpt >/dev/null 2>&1 || kept="finished, no checkpoint (--lean)"
      echo "state: $name: $kept ($(du -sh "$to/$name" | cut -f1))"
    done ;;
  restore)
    [ -d "$from" ] || { echo "$0: $from: no such folder" >&2; exit 2; }
    mkdir -p "$to/points"
    for s in "$from"/*/; do
      s=${s%/}; name=$(basename "$s"); d="$to/points/$name"
      [ -d "$s" ] || continue  # (no states yet)
      if [ -e "$d" ]; then echo "state: $name: $d exists, kept"; continue; fi
      tmp="$to/points/.$name.tmp"; rm -rf "$tmp"; mkdir -p "$tmp/checkpoints"
      cp "$s/case.resolved.yaml" "$tmp/"
      for ck in "$s"/checkpoints/*.ckpt; do [ -f "$ck" ] && cp "$ck" "$tmp/checkpoints/"; done
      gzip -dc "$s/energy.csv.gz" > "$tmp/energy.csv"
      for f in summary.json; do [ -f "$s/$f" ] && cp "$s/$f" "$tmp/"; done
      for f in final_state.csv wall_impacts.csv; do [ -f "$s/$f.gz" ] && gzip -dc "$s/$f.gz" > "$tmp/$f"; done
      # (a record's analyses: copied after energy.csv, so that they are not older than it)
      for a in analysis analysis_t100; do [ -d "$s/$a" ] && cp -r "$s/$a" "$tmp/"; done
      mv "$tmp" "$d"
      echo "state: $name restored into $d"
    done ;;
  *) usage ;;
esac
