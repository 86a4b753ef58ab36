#!/usr/bin/env bash
# The main job: installs what is missing, builds, runs the four body-force regimes on their
# slice cases and plots K* against t/t* (normalised by the NSP-NSW maximum) and a top view of
# each regime's particles coloured by speed.
#   tools/main_job.sh [--tstar X]     (default: the cases' own end, t/t* = 100)
# Runs go to runs/body-force/<regime>-slice/, figures and their CSVs to results/.
# Run it again after an interruption: finished runs are kept, stopped ones are resumed.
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
PY=/usr/bin/python3
REGIMES=(nsp-nsw nsp-sw sp-nsw sp-sw)
mkdir -p runs/body-force results

run_one() {
  local r=$1 dir=runs/body-force/$1-slice
  local set=()
  [ -n "$TSTAR" ] && set=(--set "time.end_tstar=$TSTAR")
  if [ -f "$dir/summary.json" ] && [ -z "$TSTAR" ]; then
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
printf '%s\n' "${REGIMES[@]}" | xargs -P "$(nproc)" -I{} bash -c 'run_one {} 2>&1 | sed -u "s/^/[{}] /"'
echo "main_job: the four slice runs took $(( $(date +%s) - start )) s"

dirs=(); for r in "${REGIMES[@]}"; do dirs+=("runs/body-force/$r-slice"); done
$PY tools/plots/plot_energy.py "${dirs[@]}" --labels "${REGIMES[@]^^}" --reference NSP-NSW \
    --out results/k_star.png --csv results/k_star.csv
$PY tools/plots/plot_topview.py "${dirs[@]}" --labels "${REGIMES[@]^^}" \
    --out results/topview.png --csv results/topview.csv
echo "main_job: figures in results/k_star.png and results/topview.png"
