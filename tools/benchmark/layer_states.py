#!/usr/bin/python3
"""Two slagdem builds side by side on the four regimes' fully developed wall layers.

  /usr/bin/python3 tools/benchmark/layer_states.py OLD_SLAGDEM NEW_SLAGDEM [--steps 10000] [--reps 3]
      [--states results/reproduction/state/fully_developed] [--regimes nsp-nsw,nsp-sw,sp-nsw,sp-sw]
      [--out tools/benchmark/layer_states.md]

Each state is a committed point of the fully developed sweep (its case with the regime's own
coefficients, its newest checkpoint, energy.csv.gz): each run restarts a fresh copy of it for --steps
steps, OLD and NEW alternating (OLD NEW OLD NEW ...), one at a time. Measured per run: the CPU time of
the process (task-clock from /proc: utime + stime of the child, which another load on the machine
disturbs less than the wall time) and the time loop's own wall_seconds (summary.json); reported: the
medians, the range and NEW / OLD of the medians (particle-steps per CPU second), and whether both
builds ended in the same final_state.csv (byte for byte).
"""
import argparse
import filecmp
import gzip
import json
import os
import resource
import shutil
import statistics
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))


def prepare(state, dst):
    os.makedirs(os.path.join(dst, "checkpoints"))
    shutil.copy(os.path.join(state, "case.resolved.yaml"), dst)
    cks = sorted(f for f in os.listdir(os.path.join(state, "checkpoints")) if f.endswith(".ckpt"))
    shutil.copy(os.path.join(state, "checkpoints", cks[-1]), os.path.join(dst, "checkpoints"))
    with gzip.open(os.path.join(state, "energy.csv.gz"), "rb") as f, open(os.path.join(dst, "energy.csv"), "wb") as g:
        shutil.copyfileobj(f, g)
    return cks[-1]


def run(binary, folder, steps):
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    r = subprocess.run([binary, "restart", folder, "--steps", str(steps), "--quiet"], capture_output=True, text=True)
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if r.returncode != 0:
        sys.exit(f"layer_states: {binary} restart {folder} failed ({r.returncode}):\n{r.stderr}")
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    with open(os.path.join(folder, "summary.json")) as f:
        s = json.load(f)
    return cpu, s["wall_seconds"], s["particles"], s["pair_contacts"], s["wall_contacts"], s["t_over_tstar"]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("old")
    ap.add_argument("new")
    ap.add_argument("--steps", type=int, default=10000)
    ap.add_argument("--reps", type=int, default=3)
    ap.add_argument("--states", default=os.path.join(ROOT, "results", "reproduction", "state", "fully_developed"))
    ap.add_argument("--regimes", default="nsp-nsw,nsp-sw,sp-nsw,sp-sw")
    ap.add_argument("--out", default=os.path.join(HERE, "layer_states.md"))
    a = ap.parse_args()
    builds = {"old": os.path.abspath(a.old), "new": os.path.abspath(a.new)}
    tmp = tempfile.mkdtemp(prefix="slagdem-layer-states-")
    rows = []
    try:
        for regime in a.regimes.split(","):
            found = [d for d in sorted(os.listdir(a.states)) if d.startswith(regime + "-slice_")]
            if not found:
                sys.exit(f"layer_states: no state of {regime} in {a.states}")
            state = os.path.join(a.states, found[0])
            cpu = {"old": [], "new": []}
            loop = {"old": [], "new": []}
            finals = {}
            info = None
            for rep in range(a.reps):
                for key in ("old", "new"):
                    folder = os.path.join(tmp, f"{regime}-{key}-{rep}")
                    ck = prepare(state, folder)
                    c, w, n, pc, wc, t = run(builds[key], folder, a.steps)
                    cpu[key].append(c)
                    loop[key].append(w)
                    finals.setdefault(key, os.path.join(folder, "final_state.csv"))
                    info = (ck, n, pc, wc, t)
                    print(f"{regime} {key} rep {rep + 1}: {c:.3f} s CPU, loop {w:.3f} s", flush=True)
            same = filecmp.cmp(finals["old"], finals["new"], shallow=False)
            rows.append((regime, found[0], info, cpu, loop, same))
    finally:
        shutil.rmtree(tmp, ignore_errors=True)

    def rate(n, secs):
        return n * a.steps / secs

    lines = [f"# slagdem builds side by side on the fully developed wall layers", "",
             f"`/usr/bin/python3 tools/benchmark/layer_states.py {a.old} {a.new} --steps {a.steps} --reps {a.reps}`", "",
             f"OLD = `{builds['old']}`, NEW = `{builds['new']}`; {a.steps} steps from each committed state "
             f"({os.path.relpath(a.states, ROOT)}), OLD and NEW alternating, {a.reps} runs each; particle-steps per "
             "CPU second of the process (medians, range), NEW / OLD of the medians.", "",
             "| state | t/t* at the end | particles | touching pairs / wall contacts | OLD | NEW | NEW / OLD | final states |",
             "|---|---:|---:|---:|---:|---:|---:|---|"]
    for regime, name, (ck, n, pc, wc, t), cpu, loop, same in rows:
        mo, mn = statistics.median(cpu["old"]), statistics.median(cpu["new"])
        lines.append(f"| {regime} ({ck}) | {t:.1f} | {n} | {pc} / {wc} | {rate(n, mo):.3g} ({rate(n, max(cpu['old'])):.3g}–"
                     f"{rate(n, min(cpu['old'])):.3g}) | {rate(n, mn):.3g} ({rate(n, max(cpu['new'])):.3g}–"
                     f"{rate(n, min(cpu['new'])):.3g}) | {mo / mn:.3f} | {'identical' if same else 'differ'} |")
    text = "\n".join(lines) + "\n"
    with open(a.out, "w") as f:
        f.write(text)
    print(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
