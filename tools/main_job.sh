#!/usr/bin/env bash
# The main job: installs what is missing, builds, runs the four body-force regimes on their
# slice cases, analyses their wall layers and writes a report with K* against t/t* (normalised by
# the NSP-NSW maximum), a top view of each regime's particles coloured by speed, a close-up of the
# wall layer, radial profiles and impact histograms.
#   tools/main_job.sh [--tstar X]     (default: the cases' own end, t/t* = 100)
# Runs go to runs/body-force/<regime>-slice/, the report, figures and their CSVs to results/.
# Run it again after an interruption: finished runs are kept, stopped ones are resumed
# (delete runs/ to start over, e.g. after changing a case).
set -euo pipefail
cd "$(dirname "$0")/.."
TSTAR=""
while [ $# -gt 0 ]; do
  case "$1" in
    --tstar) TSTAR="$2"; shift 2 ;;
    *) echo "usage: tools/main_job.sh [--tstar X]" >&2; exit 2 ;;
  esac
done
tools/install-deps.sh
tools/build.sh
SLAGDEM=build/dem/slagdem
REGIMES=(nsp-nsw nsp-sw sp-nsw sp-sw)
mkdir -p runs/body-force results

run_one() {
  local r=$1 dir=runs/body-force/$1-slice
  local set=()
  [ -n "$TSTAR" ] && set=(--set "time.end_tstar=$TSTAR")
  # a run that SLAGDEM_MAX_STEPS shortened is finished only while the variable is set; without it,
  # it is continued to the case's end
  local shortened=0
  grep -q '"shortened_by_max_steps"' "$dir/summary.json" 2>/dev/null && [ -z "${SLAGDEM_MAX_STEPS:-}" ] && shortened=1
  if [ -f "$dir/summary.json" ] && [ -z "$TSTAR" ] && [ "$shortened" -eq 0 ]; then
    echo "main_job: $r: finished earlier, kept ($dir)"
  elif [ -d "$dir/checkpoints" ] && ls "$dir"/checkpoints/*.ckpt >/dev/null 2>&1; then
    if [ -n "$TSTAR" ]; then "$SLAGDEM" restart "$dir" --end-tstar "$TSTAR"; else "$SLAGDEM" restart "$dir"; fi
  else
    "$SLAGDEM" run "cases/body-force/$r/slice.yaml" --out "$dir" --force "${set[@]}"
  fi
}
export -f run_one
export SLAGDEM TSTAR
start=$(date +%s)
status=0
printf '%s\n' "${REGIMES[@]}" | xargs -P "$(nproc)" -I{} bash -c 'set -o pipefail; run_one {} 2>&1 | sed -u "s/^/[{}] /"' || status=$?
echo "main_job: the four slice runs took $(( $(date +%s) - start )) s"

# plot the runs that finished; a run that stopped is named and the job fails at the end
dirs=(); labels=()
for r in "${REGIMES[@]}"; do
  if [ -f "runs/body-force/$r-slice/summary.json" ]; then dirs+=("runs/body-force/$r-slice"); labels+=("${r^^}")
  else echo "main_job: $r did not finish (see runs/body-force/$r-slice); left out of the figures" >&2; status=1; fi
done
[ ${#dirs[@]} -gt 0 ] || exit 1
# wall-layer analysis of each run and the side-by-side report with its figures
"$SLAGDEM" compare "${dirs[@]}" --labels "${labels[@]}" --reference "${dirs[0]}" --reanalyze --out results
echo "main_job: report in results/report.md; figures results/k_star.png, results/topview.png, results/wall_patch.png,"
echo "          results/profiles.png, results/impacts.png (each with the CSV of its numbers)"
[ -n "${SLAGDEM_MAX_STEPS:-}" ] && echo "main_job: SLAGDEM_MAX_STEPS=$SLAGDEM_MAX_STEPS shortened the runs: results/ shows a try-out, not results" \
  "(git checkout results restores the committed ones; without the variable the runs are continued to their end)" >&2
exit $status
