#!/usr/bin/python3
"""Runs every command block of the README and of the other READMEs a user follows, as written.

  /usr/bin/python3 tests/docs/run_readme_commands.py [--source DIR] [--work DIR] [--max-steps N]
      [--only FILE ...] [--list]

A command block is a fenced block marked ```sh (or ```bash); blocks marked otherwise (```yaml, plain
```) are examples of files or of output and are not run. The files, in this order, all in one copy:
README.md, docs/*.md, cases/**/README.md — a later block may use what an earlier one made, as a
reader going down the README does (Use 3 compares the main job's runs).

How they run:
- in a fresh copy of the checkout (its tracked and new files, no build/, no runs/) under --work, so
  that nothing of the checkout is touched; each block with `bash -e -o pipefail`, from the copy's
  top folder, HOME in the work folder (so `cmake --install build --prefix ~/.local` goes there) and
  ~/.local/bin on PATH, as the README says to put it;
- shortened by nothing but the documented variable SLAGDEM_MAX_STEPS=N (README, "Trying a
  command in seconds"): every slagdem run, restart, sweep point and coupled run ends N steps after it starts;
- the copy shares the checkout's prepared OpenFOAM headers (build-openfoam/, what
  tools/install-deps.sh prepares once per machine, as it installs the Debian packages once) and the
  user's ccache folder (so its build reuses the checkout's compilations when ccache is installed);
- the one line not run is `tools/test.sh`, the command that runs this test (CI runs it: .ci/run, which
  is checked to run exactly it).

A block that exits non-zero is a failure: its file, line, command and the end of its output are
printed and the script exits 1 after the others have run. Exit 0 when every block passed.
"""

import argparse
import glob
import os
import re
import shutil
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
SELF_COMMAND = "tools/test.sh"   # the test command: it runs this script


def doc_files(root):
    files = ["README.md"]
    files += sorted(os.path.relpath(p, root) for p in glob.glob(os.path.join(root, "docs", "*.md")))
    files += sorted(os.path.relpath(p, root) for p in glob.glob(os.path.join(root, "cases", "**", "README.md"),
                                                                  recursive=True))
    return files


FENCE = re.compile(r"^(\s*)```(\S*)\s*$")


def command_blocks(path):
    """(first line number, text) of each ```sh / ```bash block of a Markdown file."""
    blocks, cur, lang, start = [], None, None, 0
    with open(path, encoding="utf-8") as f:
        for n, line in enumerate(f, 1):
            m = FENCE.match(line)
            if m and cur is None:
                cur, lang, start = [], m.group(2).lower(), n + 1
                continue
            if m and cur is not None:
                if lang in ("sh", "bash", "shell"):
                    blocks.append((start, "".join(cur)))
                cur = None
                continue
            if cur is not None:
                cur.append(line)
    if cur is not None:
        raise SystemExit(f"{path}: a code block opened at line {start - 1} is not closed")
    return blocks


def without_self(text):
    """The block without its `tools/test.sh` lines (the command running this test)."""
    out, dropped = [], 0
    for line in text.splitlines(keepends=True):
        if line.split("#", 1)[0].strip() == SELF_COMMAND:
            out.append("\n")   # (line numbers kept)
            dropped += 1
        else:
            out.append(line)
    return "".join(out), dropped


def copy_checkout(src, dst):
    """The checkout's tracked and new (not ignored) files, as they are now, into dst."""
    listed = subprocess.run(["git", "-C", src, "ls-files", "-z", "--cached", "--others", "--exclude-standard"],
                            check=True, capture_output=True).stdout.decode().split("\0")
    for rel in listed:
        if not rel:
            continue
        s = os.path.join(src, rel)
        if not os.path.lexists(s):   # deleted in the work tree
            continue
        d = os.path.join(dst, rel)
        os.makedirs(os.path.dirname(d), exist_ok=True)
        if os.path.islink(s):
            os.symlink(os.readlink(s), d)
        else:
            shutil.copy2(s, d)
    of = os.path.join(src, "build-openfoam")
    if os.path.isdir(of):
        os.symlink(os.path.realpath(of), os.path.join(dst, "build-openfoam"))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--source", default=ROOT, help="the checkout whose READMEs are run (default: this one)")
    ap.add_argument("--work", default=None, help="scratch folder (default: a new one under $TMPDIR)")
    ap.add_argument("--max-steps", type=int, default=2000, help="SLAGDEM_MAX_STEPS for every block (default 2000)")
    ap.add_argument("--only", nargs="*", default=None, help="only these files (paths as listed by --list)")
    ap.add_argument("--list", action="store_true", help="list the blocks and exit")
    ap.add_argument("--timeout", type=float, default=1800, help="seconds a block may take (default 1800)")
    a = ap.parse_args()
    src = os.path.abspath(a.source)

    files = doc_files(src)
    if a.only is not None:
        files = [f for f in files if f in a.only]
    plan = [(f, line, text) for f in files for (line, text) in command_blocks(os.path.join(src, f))]
    if a.list:
        for f, line, text in plan:
            print(f"{f}:{line}: {len(text.splitlines())} lines")
        return 0
    if not plan:
        raise SystemExit("no command blocks found")

    # the line not run is the test command, which CI runs
    with open(os.path.join(src, ".ci", "run")) as f:
        ci = [l.strip() for l in f if l.strip() and not l.lstrip().startswith("#")]
    if f"exec {SELF_COMMAND}" not in ci:
        print(f"FAIL: .ci/run does not run {SELF_COMMAND} (the README's test command): {ci}")
        return 1

    import tempfile
    work = os.path.abspath(a.work) if a.work else tempfile.mkdtemp(prefix="slagdem-readme-")
    marker = os.path.join(work, ".readme-commands")
    if os.path.exists(marker):   # an earlier run of this script: replaced
        shutil.rmtree(work)
    elif os.path.exists(work) and os.listdir(work):
        raise SystemExit(f"{work}: not empty; give an empty or new --work folder")
    os.makedirs(work, exist_ok=True)
    open(marker, "w").close()
    copy = os.path.join(work, "slagdem")
    home = os.path.join(work, "home")
    os.makedirs(copy)
    os.makedirs(home)
    copy_checkout(src, copy)
    env = dict(os.environ)
    # ccache keeps the user's cache (its default is under HOME, which changes here), so that the
    # copy's build reuses the checkout's compilations
    if shutil.which("ccache") and "CCACHE_DIR" not in env:
        got = subprocess.run(["ccache", "-k", "cache_dir"], capture_output=True, text=True)
        if got.returncode == 0 and got.stdout.strip():
            env["CCACHE_DIR"] = got.stdout.strip()
    env.update(HOME=home, SLAGDEM_MAX_STEPS=str(a.max_steps),
               PATH=os.path.join(home, ".local", "bin") + os.pathsep + env.get("PATH", ""))
    for k in ("SLAGDEM", "SLAGDEM_FOAM", "MPIRUN"):   # the commands as written, not as this shell has them
        env.pop(k, None)
    print(f"README commands: {len(plan)} blocks of {len(files)} files in {copy} (SLAGDEM_MAX_STEPS={a.max_steps})",
          flush=True)

    failures = []
    t_all = time.time()
    for f, line, text in plan:
        body, dropped = without_self(text)
        first = next((l.strip() for l in text.splitlines() if l.strip()), "")
        log = os.path.join(work, f"{f.replace('/', '_')}-{line}.log")
        t0 = time.time()
        with open(log, "w") as out:
            try:
                rc = subprocess.run(["bash", "-e", "-o", "pipefail", "-c", body], cwd=copy, env=env,
                                    stdout=out, stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL,
                                    timeout=a.timeout).returncode
            except subprocess.TimeoutExpired:
                rc = "timeout"
        secs = time.time() - t0
        note = f" ({SELF_COMMAND}: run by CI)" if dropped else ""
        print(f"{'ok  ' if rc == 0 else 'FAIL'} {f}:{line} {secs:7.1f} s  {first[:90]}{note}", flush=True)
        if rc != 0:
            with open(log, errors="replace") as g:
                tail = g.readlines()[-40:]
            print(f"     exit {rc}; the block:\n" + "".join("       | " + l for l in text.splitlines(True)) +
                  f"     the end of its output ({log}):\n" + "".join("       > " + l for l in tail), flush=True)
            failures.append(f"{f}:{line}")
    print(f"README commands: {len(plan) - len(failures)} of {len(plan)} blocks passed in {time.time() - t_all:.0f} s"
          + (f"; failed: {', '.join(failures)}" if failures else ""))
    if not failures and not a.work:
        shutil.rmtree(work, ignore_errors=True)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
