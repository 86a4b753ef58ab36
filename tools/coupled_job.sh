#!/usr/bin/env bash
# Drag against body force: runs the four coupled slice cases (cases/coupled/<regime>/slice: the
# swirling gas of slagdemFoam drives the particles) and compares their wall layers with the
# body-force slice runs of the main job (tools/main_job.sh, which must have run first).
#   tools/coupled_job.sh
# Runs go to runs/coupled/<regime>/ (a copy of the committed case, its DEM run folder dem/), the
# report, figures and their CSVs to results/drag-vs-body-force/. Run it again after an
# interruption: finished runs are kept, stopped ones continue from their last gas write time, and
# so do runs that ended before the committed case's endTime (after endTime was raised). Delete
# runs/coupled/ to start over after any other change of a case.
set -euo pipefail
cd "$(dirname "$0")/.."
[ $# -eq 0 ] || { echo "usage: tools/coupled_job.sh" >&2; exit 2; }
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
mkdir -p runs/coupled results

# the committed case's endTime, as the name of its time folder
end_time() { awk '$1 == "endTime" { sub(";", "", $2); print $2 }' "cases/coupled/$1/slice/system/controlDict"; }
# a run that reached the committed case's endTime
finished() { [ -f "runs/coupled/$1/dem/summary.json" ] && [ -d "runs/coupled/$1/$(end_time "$1")" ]; }
export -f end_time finished

run_one() {
  local r=$1 dir=runs/coupled/$1 case=cases/coupled/$1/slice end
  end=$(end_time "$r")
  if finished "$r"; then
    echo "coupled_job: $r: finished earlier, kept ($dir)"
  elif [ -d "$dir/dem/checkpoints" ] && ls "$dir"/dem/checkpoints/*.ckpt >/dev/null 2>&1; then
    # a stopped run, or one that ended before the committed case's endTime: on to that time
    cp "$case/system/controlDict" "$dir/system/controlDict"
    cp "$case/dem.yaml" "$dir/dem.yaml"
    echo "coupled_job: $r: continuing from its last gas write time to t = $end s"
    (cd "$dir" && "$SLAGDEM_FOAM" >> log.slagdemFoam 2>&1) || { echo "coupled_job: $r failed: see $dir/log.slagdemFoam"; tail -5 "$dir/log.slagdemFoam"; return 1; }
  else
    rm -rf "$dir"
    cp -r "cases/coupled/$r/slice" "$dir"
    "$dir/Allclean"  # (outputs of a run of the case in the source tree are not copied on)
    echo "coupled_job: $r: running $dir (log: $dir/log.slagdemFoam)"
    "$dir/Allrun"
  fi
}
export -f run_one
start=$(date +%s)
status=0
printf '%s\n' "${REGIMES[@]}" | xargs -P "$(nproc)" -I{} bash -c 'set -o pipefail; run_one {} 2>&1 | sed -u "s/^/[{}] /"' || status=$?
echo "coupled_job: the four coupled runs took $(( $(date +%s) - start )) s"

dirs=(); labels=()
for r in "${REGIMES[@]}"; do dirs+=("runs/body-force/$r-slice"); labels+=("${r^^} body force"); done
for r in "${REGIMES[@]}"; do
  if finished "$r"; then dirs+=("runs/coupled/$r/dem"); labels+=("${r^^} drag")
  else echo "coupled_job: $r did not finish (see runs/coupled/$r); left out of the figures" >&2; status=1; fi
done
"$SLAGDEM" compare "${dirs[@]}" --labels "${labels[@]}" --reference "${dirs[0]}" --reanalyze --out results/drag-vs-body-force
/usr/bin/python3 tools/openfoam/impact_distributions.py $(for k in "${!dirs[@]}"; do printf '%s=%s ' "${labels[$k]// /_}" "${dirs[$k]}"; done) \
  > results/drag-vs-body-force/first_impacts.md
echo "coupled_job: report in results/drag-vs-body-force/report.md (first-impact distributions: first_impacts.md)"
exit $status
