#!/usr/bin/env bash
# Runs (or continues) one study of the reproduction and copies its results into results/reproduction/.
#
#   tools/studies/reproduction/run.sh STUDY [-j N] [--dry-run]
#                                                      STUDY: seed_spread, tangential_ratio, insertion,
#                                                      packing, wall_rolling, cohesion, rolling, time_step,
#                                                      sticky_dt, fully_developed, full_height, example
#
# 1. restores the committed states of STUDY (results/reproduction/state/STUDY/, see state.sh) into
#    runs/reproduction/STUDY/ for points that are not there yet;
# 2. runs `slagdem sweep tools/studies/reproduction/STUDY.yaml --out runs/reproduction/STUDY --reuse
#    runs/reproduction/seed_spread` (it keeps finished points, resumes stopped ones, and starts a point
#    whose case a finished seed_spread run has — the shipped reading — from a copy of that run; points
#    whose committed rows say finished but that are not here run last);
# 3. copies sweep.csv (keeping the committed rows of points finished on another machine and not here,
#    committed_rows.py), sweep.json and the figures to results/reproduction/STUDY/ (fully_developed also:
#    `slagdem compare` of its four runs at the state reached, in results/reproduction/fully_developed/compare/),
#    and saves the states of the points into results/reproduction/state/STUDY/ (see state.sh): the long
#    studies' (fully_developed, sticky_dt, and full_height while unfinished) with checkpoints; a reading
#    study's as records (a finished point's energy.csv and analyses, about 0.2 MB; an unfinished one's
#    checkpoint), so that every study continues on another machine.
# Stop it with Ctrl-C (the running points write checkpoints); run it again to continue.
set -euo pipefail
cd "$(dirname "$0")/../../.."
[ $# -ge 1 ] || { echo "usage: $0 STUDY [-j N]" >&2; exit 2; }
study=$1; shift
here=tools/studies/reproduction
[ -f "$here/$study.yaml" ] || { echo "$0: no study '$study' ($here/$study.yaml)" >&2; exit 2; }
SLAGDEM=${SLAGDEM:-build/dem/slagdem}
out=runs/reproduction/$study
state=results/reproduction/state/$study
res=results/reproduction/$study
mkdir -p "$out/points"
[ -d "$state" ] && "$here/state.sh" restore "$state" "$out"
reuse=()
# the shipped reading's points are copies of seed_spread's runs: its records first, where they are not here
[ "$study" != seed_spread ] && [ -d results/reproduction/state/seed_spread ] &&
  "$here/state.sh" restore results/reproduction/state/seed_spread runs/reproduction/seed_spread > /dev/null
[ "$study" != seed_spread ] && [ -d runs/reproduction/seed_spread/points ] && reuse=(--reuse runs/reproduction/seed_spread)
# points finished on another machine before their records were kept: their committed rows stand for
# them (report.py), and they are run again after the others
defer=()
while read -r p; do [ -n "$p" ] && defer+=(--defer "$p"); done < <(/usr/bin/python3 "$here/committed_rows.py" defer "$res/sweep.csv" "$out/points")
status=0
"$SLAGDEM" sweep "$here/$study.yaml" --out "$out" "${reuse[@]}" "${defer[@]}" "$@" || status=$?
# --dry-run lists what would run: nothing is copied to results/ or saved as state
for a in "$@"; do [ "$a" = --dry-run ] && exit $status; done
mkdir -p "$res"
for f in "$out"/sweep.json "$out"/*.png "$out"/k_star_*.csv "$out"/metrics_vs_*.csv; do
  [ -f "$f" ] && cp "$f" "$res/"
done
# sweep.csv: the committed rows of points finished elsewhere and not (yet) here are kept
[ -f "$out/sweep.csv" ] && /usr/bin/python3 "$here/committed_rows.py" merge "$out/sweep.csv" "$res/sweep.csv"
if [ "$study" = fully_developed ]; then
  # the study's Figs. 6-8: K* to the end, top views and wall close-ups at the state reached
  dirs=(); labels=()
  for r in nsp-nsw nsp-sw sp-nsw sp-sw; do
    d=$(ls -d "$out/points/$r-slice_"* 2>/dev/null | head -1 || true)
    [ -n "$d" ] && [ -f "$d/energy.csv" ] && { dirs+=("$d"); labels+=("${r^^}"); }
  done
  [ ${#dirs[@]} -gt 0 ] && "$SLAGDEM" compare "${dirs[@]}" --labels "${labels[@]}" --reanalyze --quiet \
    --out "$res/compare" || true
fi
unfinished=0
[ -f "$out/sweep.json" ] && grep -q '"status": "\(stopped\|not run\|continued\)' "$out/sweep.json" && unfinished=1
[ $status -ne 0 ] && unfinished=1
# every study continues across machines (sticky_dt's 1e-10 s point is hours of one core: its states are
# kept, finished or not; the full case's finished points without their 12 MB checkpoints)
if [ "$study" = fully_developed ] || [ "$study" = full_height ] || [ "$study" = sticky_dt ]; then
  if [ $unfinished -eq 1 ] || [ "$study" != full_height ]; then
    lean=(); [ "$study" != fully_developed ] && lean=(--lean)
    "$here/state.sh" save "$out" "$state" "${lean[@]}"
  fi
elif [ "$study" != example ]; then
  "$here/state.sh" save "$out" "$state" --record
fi
exit $status
