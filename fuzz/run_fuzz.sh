#!/usr/bin/env bash
# The bounded fuzz runs (CTest runs these; see README: Robustness).
#   fuzz/run_fuzz.sh build DIR            configure and build the fuzz targets with clang++ in DIR
#   fuzz/run_fuzz.sh run DIR TARGET SECS  run TARGET for SECS seconds on a fresh corpus seeded from the
#                                         repository; fails on a crash, a leak, a hang (10 s per input)
#                                         or more than 2 GB of memory, naming the input that did it
set -euo pipefail
src=$(cd "$(dirname "$0")/.." && pwd)
mode=$1 dir=$2
case "$mode" in
  build)
    cxx=${SLAGDEM_FUZZ_CXX:-clang++}
    cmake -S "$src" -B "$dir" -DCMAKE_CXX_COMPILER="$cxx" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSLAGDEM_FUZZ=ON \
          -DSLAGDEM_BUILD_TESTS=OFF -DSLAGDEM_BUILD_BENCHMARKS=OFF -DSLAGDEM_OPENFOAM=OFF -DSLAGDEM_MPI=OFF > "$dir.configure.log" 2>&1 \
      || { cat "$dir.configure.log"; exit 1; }
    cmake --build "$dir" -j"$(nproc)" --target fuzz_case_reader fuzz_particle_file
    ;;
  run)
    target=$3 secs=$4
    corpus="$dir/corpus/$target" artifacts="$dir/artifacts/$target"
    rm -rf "$corpus" "$artifacts"
    mkdir -p "$corpus" "$artifacts"
    extra=()
    if [ "$target" = fuzz_case_reader ]; then
      cp "$src"/cases/body-force/*/*.yaml "$src"/tests/cli/bad_inputs/*.yaml "$src"/tests/data/bad_cases/*.yaml \
         "$src"/fuzz/seeds/*.yaml "$corpus"/ 2>/dev/null || true
      extra=(-dict="$src/fuzz/case_reader.dict")
    else
      # the first byte picks the case the file is read against (see fuzz_particle_file.cpp)
      for f in "$src"/tests/cli/bad_inputs/*.csv "$src"/fuzz/seeds/particle_file/*.csv; do
        for sel in 0 1 2; do { printf '%s' "$sel"; cat "$f"; } > "$corpus/$sel-$(basename "$f")"; done
      done
    fi
    echo "fuzz: $target for $secs s on $(ls "$corpus" | wc -l) seeds"
    status=0
    "$dir/fuzz/$target" -max_total_time="$secs" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
      -artifact_prefix="$artifacts/" "${extra[@]}" "$corpus" 2>&1 \
      | grep -av -e '^#[0-9]*[[:space:]]*\(NEW\|REDUCE\|pulse\)' -e '^[[:space:]]*NEW_FUNC' -e '" # Uses: ' \
      || status=${PIPESTATUS[0]}
    if [ "$status" -ne 0 ] || [ -n "$(ls -A "$artifacts")" ]; then
      echo "fuzz: $target FAILED (exit $status); inputs that did it: $(ls "$artifacts")" >&2
      exit 1
    fi
    echo "fuzz: $target: no crash, leak or hang"
    ;;
  *) echo "usage: fuzz/run_fuzz.sh build DIR | run DIR TARGET SECONDS" >&2; exit 2 ;;
esac
