#!/usr/bin/env bash
# Drag against body force: runs the four coupled slice cases (cases/coupled/<regime>/slice: the
# swirling gas of slagdemFoam drives the particles) and compares their wall layers with the
# body-force slice runs at matched states: at both plateaus (the coupled runs' final states against
# the reproduction's fully developed body-force runs, restored from their committed states) and at
# the same number of particles that have reached the wall (against the body-force slice cases run
# again with a frame every t*, runs/body-force-frames/); the first-impact distributions of the whole
# runs against the main job's runs (tools/main_job.sh must have run first).
#   tools/coupled_job.sh [--end-time T] [--wall-reached N]
#     --end-time T      a shortened job: every coupled run to T seconds of gas time (the slices' own end
#                       is 0.09 s) in runs/coupled-T<T>/, its report in runs/coupled-T<T>/report/
#                       (results/ is only written by the full job)
#     --wall-reached N  the second comparison at N particles at the wall (default 2500: every run of
#                       both kinds gets there; the body force's SP-SW has 2611 at its end, t/t* = 100)
# Runs go to runs/coupled/<regime>/ (a copy of the committed case, its DEM run folder dem/), the
# reports, figures and their CSVs to results/drag-vs-body-force/ (at the plateaus) and its
# wall_reached/, the table of both to results/drag-vs-body-force/matched.md. Run it again after an
# interruption: finished runs are kept, stopped ones continue from their last gas write time, and
# so do runs that ended before the committed case's endTime (after endTime was raised). Delete
# runs/coupled/ to start over after any other change of a case.
set -euo pipefail
cd "$(dirname "$0")/.."
END=""
WALL_REACHED=2500
while [ $# -gt 0 ]; do
  case "$1" in
    --end-time) END="${2:-}"; shift 2 || true ;;
    --wall-reached) WALL_REACHED="${2:-}"; shift 2 || true ;;
    *) echo "usage: tools/coupled_job.sh [--end-time T] [--wall-reached N]" >&2; exit 2 ;;
  esac
done
if [ -n "$END" ] && ! awk -v t="$END" 'BEGIN { exit !(t + 0 > 0 && t == t + 0) }'; then
  echo "coupled_job: --end-time needs a time > 0 in s, got '$END'" >&2; exit 2
fi
case "$WALL_REACHED" in
  ''|*[!0-9]*|0*) echo "coupled_job: --wall-reached needs a number of particles >= 1, got '$WALL_REACHED'" >&2; exit 2 ;;
esac
RUNS=runs/coupled
REPORT=results/drag-vs-body-force
[ -n "$END" ] && RUNS=runs/coupled-T$END && REPORT=$RUNS/report
REGIMES=(nsp-nsw nsp-sw sp-nsw sp-sw)
for r in "${REGIMES[@]}"; do
  if [ ! -f "runs/body-force/$r-slice/summary.json" ]; then
    echo "coupled_job: runs/body-force/$r-slice has not finished: run tools/main_job.sh first" >&2
    exit 2
  fi
done
tools/install-deps.sh
tools/build.sh
SLAGDEM=$PWD/build/dem/slagdem
SLAGDEM_FOAM=$PWD/build/solver/slagdemFoam
[ -x "$SLAGDEM_FOAM" ] || { echo "coupled_job: $SLAGDEM_FOAM was not built (see the OpenFOAM part of tools/build.sh)" >&2; exit 1; }
: "${WM_PROJECT_DIR:=/usr/share/openfoam}"
: "${FOAM_ETC:=$WM_PROJECT_DIR/etc}"
export WM_PROJECT_DIR FOAM_ETC SLAGDEM_FOAM
mkdir -p "$RUNS" "$REPORT"
export RUNS END

# the run's endTime (the committed case's, or --end-time), as the name of its time folder
end_time() {
  if [ -n "$END" ]; then echo "$END"
  else awk '$1 == "endTime" { sub(";", "", $2); print $2 }' "cases/coupled/$1/slice/system/controlDict"; fi
}
# the run's controlDict (to $2, the run starting at its time $3): the committed one; with --end-time
# its endTime, and a write time at that end when the rest of the run is shorter than the write
# interval (OpenFOAM counts write times from the start time): the state it is kept or continued by
control_dict() {
  local c=cases/coupled/$1/slice/system/controlDict
  if [ -z "$END" ]; then cp "$c" "$2"; return; fi
  local wi
  wi=$(awk '$1 == "writeInterval" { sub(";", "", $2); print $2 }' "$c")
  awk -v e="$END" -v s="${3:-0}" -v w="$wi" '
    $1 == "endTime" { print "endTime         " e ";"; next }
    $1 == "writeInterval" && e - s < w + 0 { printf "writeInterval   %.12g;\n", e - s; next }
    { print }' "$c" > "$2"
}
# the latest time folder of a run (0 for a new one)
latest_time() { ls -d "$1"/[0-9]* 2>/dev/null | xargs -n1 basename | sort -g | tail -1; }
# a run that reached its endTime
# (a run shortened by SLAGDEM_MAX_STEPS counts as finished only while the variable is set; without
# it, the run is continued to its endTime)
finished() {
  [ -f "$RUNS/$1/dem/summary.json" ] &&
    { [ -d "$RUNS/$1/$(end_time "$1")" ] ||
      { [ -n "${SLAGDEM_MAX_STEPS:-}" ] && grep -q '"shortened_by_max_steps"' "$RUNS/$1/dem/summary.json"; }; }
}
export -f end_time control_dict latest_time finished

run_one() {
  local r=$1 dir=$RUNS/$1 case=cases/coupled/$1/slice end
  end=$(end_time "$r")
  if finished "$r"; then
    echo "coupled_job: $r: finished earlier, kept ($dir)"
    return 0
  elif [ -d "$dir/dem/checkpoints" ] && ls "$dir"/dem/checkpoints/*.ckpt >/dev/null 2>&1; then
    # a stopped run, or one that ended before its endTime: on to that time
    control_dict "$r" "$dir/system/controlDict" "$(latest_time "$dir")"
    cp "$case/dem.yaml" "$dir/dem.yaml"
    echo "coupled_job: $r: continuing from its last gas write time to t = $end s (log: $dir/log.slagdemFoam)"
  else
    rm -rf "$dir"
    cp -r "$case" "$dir"
    "$dir/Allclean"  # (outputs of a run of the case in the source tree are not copied on)
    control_dict "$r" "$dir/system/controlDict" 0
    echo "coupled_job: $r: running $dir to t = $end s (log: $dir/log.slagdemFoam)"
    (cd "$dir" && blockMesh > log.blockMesh 2>&1) || { echo "coupled_job: $r: blockMesh failed: see $dir/log.blockMesh"; return 1; }
  fi
  # the solver's progress lines on the terminal, everything in the log
  local rc
  (cd "$dir" && "$SLAGDEM_FOAM" 2>&1; echo $? > .status) | tee -a "$dir/log.slagdemFoam" \
    | { grep --line-buffered '^Coupling: DEM step' || true; }
  rc=$(cat "$dir/.status"); rm -f "$dir/.status"
  [ "$rc" = 0 ] || { echo "coupled_job: $r failed: see $dir/log.slagdemFoam"; tail -5 "$dir/log.slagdemFoam"; return 1; }
}
export -f run_one
start=$(date +%s)
status=0
printf '%s\n' "${REGIMES[@]}" | xargs -P "$(nproc)" -I{} bash -c 'set -o pipefail; run_one {} 2>&1 | sed -u "s/^/[{}] /"' || status=$?
echo "coupled_job: the four coupled runs took $(( $(date +%s) - start )) s"

drag=(); drag_labels=()
for r in "${REGIMES[@]}"; do
  if finished "$r"; then drag+=("$RUNS/$r/dem"); drag_labels+=("${r^^} drag")
  else echo "coupled_job: $r did not finish (see $RUNS/$r); left out of the comparison" >&2; status=1; fi
done
# 1. at both plateaus: each coupled run's final state (its case ends past its plateau,
#    cases/coupled/README.md) against the body force's fully developed run (the reproduction's
#    fully_developed study, restored from its committed states where it is not here)
tools/studies/reproduction/state.sh restore results/reproduction/state/fully_developed runs/reproduction/fully_developed > /dev/null
dirs=(); labels=()
for r in "${REGIMES[@]}"; do
  d=$(ls -d runs/reproduction/fully_developed/points/"$r"-slice_* 2>/dev/null | head -1 || true)
  [ -n "$d" ] && [ -f "$d/final_state.csv" ] || { echo "coupled_job: no fully developed body-force run of $r (tools/studies/reproduction/run.sh fully_developed)" >&2; exit 1; }
  dirs+=("$d"); labels+=("${r^^} body force")
done
"$SLAGDEM" compare "${dirs[@]}" "${drag[@]}" --labels "${labels[@]}" "${drag_labels[@]}" --reference "${dirs[0]}" \
  --reanalyze --out "$REPORT"
# 2. at the same number of particles that have reached the wall: the body-force slice cases run again
#    with a frame every t* (runs/body-force-frames/; the main job's runs have one every 10 t*, and
#    the same trajectories) and the coupled runs (frames at the gas write times, every 15 t*), each at
#    its frame nearest the step at which WALL_REACHED particles had touched the wall
frames_one() {
  local r=$1 dir=runs/body-force-frames/$1-slice
  local shortened=0
  grep -q '"shortened_by_max_steps"' "$dir/summary.json" 2>/dev/null && [ -z "${SLAGDEM_MAX_STEPS:-}" ] && shortened=1
  if [ -f "$dir/summary.json" ] && [ "$shortened" -eq 0 ]; then
    echo "coupled_job: $r: body-force run with a frame every t* finished earlier, kept ($dir)"
  elif [ -d "$dir/checkpoints" ] && ls "$dir"/checkpoints/*.ckpt >/dev/null 2>&1; then
    "$SLAGDEM" restart "$dir"
  else
    "$SLAGDEM" run "cases/body-force/$r/slice.yaml" --out "$dir" --force --set output.frame_every_tstar=1
  fi
}
export -f frames_one
export SLAGDEM
mkdir -p runs/body-force-frames
printf '%s\n' "${REGIMES[@]}" | xargs -P "$(nproc)" -I{} bash -c 'set -o pipefail; frames_one {} 2>&1 | sed -u "s/^/[{}] /"' || status=$?
bf=(); for r in "${REGIMES[@]}"; do bf+=("runs/body-force-frames/$r-slice"); done
short=()
for d in "${bf[@]}" "${drag[@]}"; do
  n=$(( $(wc -l < "$d/wall_impacts.csv") - 1 ))  # (one row per particle: its first wall impact)
  [ "$n" -lt "$WALL_REACHED" ] && short+=("$d: $n")
done
rm -rf "$REPORT/wall_reached"
if [ ${#short[@]} -eq 0 ]; then
  "$SLAGDEM" compare "${bf[@]}" "${drag[@]}" --labels "${labels[@]}" "${drag_labels[@]}" --reference "${bf[0]}" \
    --wall-reached "$WALL_REACHED" --reanalyze --out "$REPORT/wall_reached"
else
  echo "coupled_job: fewer than $WALL_REACHED particles reached the wall in: ${short[*]}; no comparison at $WALL_REACHED particles (--wall-reached)" >&2
  # (a shortened job gets no particle to the wall; the full one must)
  [ -z "$END" ] && [ -z "${SLAGDEM_MAX_STEPS:-}" ] && status=1
fi
# the first-impact distributions over the whole runs (the main job's body-force runs, 20 ms)
/usr/bin/python3 tools/openfoam/impact_distributions.py \
  $(for k in "${!REGIMES[@]}"; do printf '%s=%s ' "${labels[$k]// /_}" "runs/body-force/${REGIMES[$k]}-slice"; done) \
  $(for k in "${!drag[@]}"; do printf '%s=%s ' "${drag_labels[$k]// /_}" "${drag[$k]}"; done) > "$REPORT/first_impacts.md"
/usr/bin/python3 tools/openfoam/matched_table.py --plateau "$REPORT" --wall-reached "$REPORT/wall_reached" \
  --impacts "$REPORT/first_impacts.md" > "$REPORT/matched.md"
echo "coupled_job: at both plateaus: $REPORT/report.md; at $WALL_REACHED particles at the wall: $REPORT/wall_reached/report.md;"
echo "coupled_job: first-impact distributions: $REPORT/first_impacts.md; the table of both: $REPORT/matched.md"
exit $status
