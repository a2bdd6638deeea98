#!/usr/bin/python3
"""The documented commands, run as written against this build (ctest: docs.commands).

The commands are read from the documents, not copied here: the shell blocks of README.md's
sections (README_SECTIONS says which run and why the others do not) and its Python blocks,
docs/python_example.py (through the README's own command for it), and every command that
docs/benchmarks.md gives, in a code span or a shell block, scaled down by SCALE (that file
measures at sizes this check has no time for). `isocast` is the built binary (first on PATH);
each command runs in WORK_DIR, laid out as a checkout: data/, scripts/, bench/ and build/ link
to the real ones, docs/ holds the examples. Inputs the README invents (scan.raw, the series
phases/phase_*.nrrd, the array of its Python block) are made first. A command that cannot run
here matches NOT_RUN, with the reason, and is listed; every other command runs, and one that
fails fails the test, named with its output.

Usage: docs_commands_test.py SOURCE_DIR BUILD_DIR WORK_DIR
"""
import json
import os
import pathlib
import re
import shutil
import subprocess
import sys
import time

import numpy as np

SOURCE = BUILD = WORK = DATA = None  # main() sets them (the module is imported by SCALED_ISOCAST)

# README.md sections whose shell blocks run; the others, with why not.
README_SECTIONS = {
    "Using it": None,
    "From Python": None,
    "isocast": "installs, builds and tests the tree (CI's own steps: scripts/test.sh runs the "
               "demo after ctest; web.sh serves until stopped)",
    "Distributed: a volume split over MPI ranks":
        "mpirun over 4 ranks, a 2048^3 built-in, the strong-scaling runs (minutes); "
        "tests/cli_distributed_test.cpp runs `mpirun -np 1..4 isocast render --distributed`",
    "Viewer": "opens a window and waits for the user, and the render reads the view it saved "
              "(CliView.* drives both under xvfb-run with --script)",
    "Benchmark suite": "the suite's runs take 2 to 15 minutes; docs/benchmarks.md's `isocast "
                       "bench` commands run below, on scaled-down manifests",
}

# Commands that do not run here, by pattern, with the reason.
NOT_RUN = [
    (r"^(/usr/bin/python3 -m venv|v/bin/|/usr/bin/python3 -m pip wheel)",
     "pip builds and installs the tree into a venv (minutes); ctest's python.venv_install does"),
    (r"^cmake ", "reconfigures or installs the build under test; install.find_package_consumer "
                 "and python.venv_install test the install"),
    (r"^build/bin/(render_bench|adaptive_bench|micro_bench)|^scripts/bench\.sh",
     "the benchmark programs are built with -DISOCAST_BUILD_BENCHMARKS=ON (scripts/bench.sh), "
     "which CI's build (scripts/build.sh) leaves off"),
    (r"^isocast_tests ", "GoogleTest cases of the build, which ctest runs"),
    (r"^isocast bench .*--backend gl",
     "on llvmpipe the GL suite takes minutes even at 64x64 (a GL kernel variant compiles in "
     "seconds there); ctest's GL tests (GlParity.*, GlCertify.*) and the GPU bundle's smoke run "
     "(gpu_bundle.clean_env) run the same GL frames"),
    (r"^scripts/summarize_twopass\.py", "retired, as the text says"),
    (r"^scripts/gpu_bench\.sh|gpu-bundle/run\.sh", "runs on a GPU machine (the device tool)"),
    (r"^scripts/gpu_bundle\.sh", "ctest's gpu_bundle.clean_env makes and runs the bundle"),
    (r"^scripts/(demo|build|build_web|test|test_web)\.sh", "a step of scripts/test.sh itself"),
    (r"^node bench/web/", "needs the web build (scripts/build_web.sh; scripts/test_web.sh)"),
    (r"^node web/serve\.mjs", "serves the page until stopped (as scripts/web.sh does); the "
                              "browser tests of scripts/test_web.sh start it"),
    (r"^(\S+=\S+ )*scripts/bench_compare\.sh",
     "builds another commit of the tree in a worktree before it measures (minutes)"),
    (r"^scripts/distributed_bench\.sh|^mpirun|--distributed",
     "mpirun over 1..4 ranks at 1024x1024 (minutes); tests/cli_distributed_test.cpp runs mpirun"),
    (r" \.\.\. ", "a sketch: `...` stands for a part left out (at the end, it is dropped)"),
]
# Code spans of docs/benchmarks.md that name a command or an option in the text, not a run.
NAMES = [
    (r"^(isocast|/usr/bin/time)( [a-z]+)?$|^scripts/\S+\.py$",
     "a command named in the text, without its arguments"),
    (r"^isocast info --raw-dims \S+$|^isocast render --(view-file|stats)$",
     "an option named in the text, without the file it reads"),
]

# docs/benchmarks.md's runs, scaled down to this check's time (README's run as written): each
# option's value, in its commands and in the scripts it runs (through ISOCAST_BIN, which
# scripts/time_bench.sh takes, set to SCALED_ISOCAST).
SCALE = {
    "--frames": lambda v: str(min(int(v), 3)),
    # WxW: the text's placeholder for the sizes it lists.
    "--size": lambda v: v if all(s.isdigit() and int(s) <= 256 for s in v.split("x"))
    else "256x256",
    "--builtin-size": lambda v: str(min(int(v), 64)),
}
SCALED_ISOCAST = """#!/usr/bin/python3
# The built isocast with its arguments scaled down as tests/docs_commands_test.py's SCALE says.
import importlib.util, os, sys
spec = importlib.util.spec_from_file_location("docs", {test!r})
docs = importlib.util.module_from_spec(spec)
spec.loader.exec_module(docs)
os.execv({bin!r}, [{bin!r}] + docs.scale_args(sys.argv[1:]))
"""
# A manifest of `isocast bench` (its default, bench/manifests/quick.json, when none is given) is
# run as a copy at 64x64, n 1 and 5, one repetition, its first model alone (the one its scaling
# study uses), and the VTK peers off (ctest's peer.vtk_render runs the peer).
SMALL_BENCH = {"sizes": ["64x64"], "n": [1, 5], "reps": 1, "warmup": 0, "auto_frames": 2}


def fenced_blocks(text):
    """(section heading, language, body) of each fenced block."""
    section, out, lines, i = "", [], text.splitlines(), 0
    while i < len(lines):
        heading = re.match(r"^#+\s+(.*)", lines[i])
        if heading:
            section = heading.group(1).strip()
        fence = re.match(r"^```(\w*)\s*$", lines[i])
        if fence:
            end = next(j for j in range(i + 1, len(lines)) if lines[j].startswith("```"))
            out.append((section, fence.group(1), "\n".join(lines[i + 1:end])))
            i = end
        i += 1
    return out


def strip_comment(line):
    """The line without a trailing shell comment (a # after a space, outside quotes)."""
    quote = None
    for i, c in enumerate(line):
        if quote:
            quote = None if c == quote else quote
        elif c in "'\"":
            quote = c
        elif c == "#" and (i == 0 or line[i - 1].isspace()):
            return line[:i].rstrip()
    return line.rstrip()


def shell_commands(body):
    """The commands of a shell block: continuation lines joined, comments dropped."""
    out, pending = [], ""
    for line in body.splitlines():
        pending += line
        if pending.endswith("\\"):
            pending = pending[:-1] + " "
            continue
        command = " ".join(strip_comment(pending).split())
        pending = ""
        if command:
            out.append(command)
    return out


def readme_commands():
    text = (SOURCE / "README.md").read_text()
    shell, python, skipped = [], [], []
    for section, lang, body in fenced_blocks(text):
        if lang == "python":
            python.append(body)
        elif lang == "sh":
            if section not in README_SECTIONS:
                raise SystemExit(f"README.md: section '{section}' has a shell block that "
                                 "README_SECTIONS does not list (run it, or say why not)")
            reason = README_SECTIONS[section]
            for c in shell_commands(body):
                (skipped.append((c, reason)) if reason else shell.append(c))
    return shell, python, skipped


def benchmark_commands():
    """Every command docs/benchmarks.md gives: its shell blocks' and its code spans'."""
    text = (SOURCE / "docs" / "benchmarks.md").read_text()
    out = []
    for _, lang, body in fenced_blocks(text):
        if lang == "sh":
            out += shell_commands(body)
    prose = re.sub(r"^```.*?^```", "", text, flags=re.S | re.M)
    for span in re.findall(r"`([^`]+)`", prose):
        span = " ".join(span.split())
        if re.match(r"(isocast( |$)|isocast_tests |build/bin/|scripts/|/usr/bin/time|node |mpirun"
                    r"|OUT=)", span):
            out.append(span)
    return list(dict.fromkeys(out))  # each once, in the order given


def expand_optional(command):
    """`a [b]`: both `a` and `a b`."""
    m = re.search(r" \[([^\]]+)\]", command)
    if not m:
        return [command]
    return [command[:m.start()] + command[m.end():],
            command[:m.start()] + " " + m.group(1) + command[m.end():]]


def small_manifest(path):
    """A copy of manifest `path` (in WORK), scaled down as SMALL_BENCH says."""
    m = json.loads((SOURCE / path).read_text())
    m.update(SMALL_BENCH)
    m["models"] = m["models"][:1]
    if "sheet" in m:
        m["sheet"].update(n=[5], size="64x64")
    if "scaling" in m:
        m["scaling"].update(model=m["models"][0]["name"], image_sizes=["64x64", "128x128"],
                            volume_sizes=[32, 64], volume_image_size="64x64", reps=1)
        m["scaling"].pop("gpu_image_sizes", None)
    if "peers" in m:
        m["peers"]["enabled"] = False
    out = WORK / "small" / pathlib.Path(path).name
    out.parent.mkdir(exist_ok=True)
    out.write_text(json.dumps(m, indent=2))
    return str(out.relative_to(WORK))


def scale_args(args):
    args = list(args)
    for i in range(len(args) - 1):
        if args[i] in SCALE:
            args[i + 1] = SCALE[args[i]](args[i + 1])
    return args


def scale(command):
    command = " ".join(scale_args(command.split(" ")))
    if re.match(r"isocast bench( |$)", command):
        if "--manifest" not in command:  # its default, said out loud, then scaled
            command += " --manifest bench/manifests/quick.json"
        command = re.sub(r"--manifest (\S+)", lambda m: "--manifest " + small_manifest(m[1]),
                         command)
    return command


# ---------------------------------------------------------------- the inputs the README invents
def make_raw(command):
    """scan.raw with the dimensions and type the command gives it: a CT-like box in air."""
    dims = [int(v) for v in re.search(r"--raw-dims (\S+)", command)[1].split(",")]
    kind = re.search(r"--raw-type (\S+)", command)
    voxels = np.full(dims[::-1], -1000, np.dtype(kind[1] if kind else "uint8").newbyteorder("<"))
    z, y, x = (slice(d // 4, 3 * d // 4) for d in dims[::-1])
    voxels[z, y, x] = 1000
    voxels.tofile(WORK / "scan.raw")


def make_phases(_):
    """phases/phase_0.nrrd .. phase_9.nrrd: a ball growing step by step (a float NRRD each)."""
    (WORK / "phases").mkdir(exist_ok=True)
    r = np.linalg.norm(np.mgrid[-16:16, -16:16, -16:16] + 0.5, axis=0)
    for t in range(10):
        header = ("NRRD0004\ntype: float\ndimension: 3\nsizes: 32 32 32\nspacing: 1 1 1\n"
                  "encoding: raw\nendian: little\n\n")
        with open(WORK / "phases" / f"phase_{t}.nrrd", "wb") as f:
            f.write(header.encode())
            f.write((6.0 + t - r).astype("<f4").tobytes())


INPUTS = [(r"--volume scan\.raw", make_raw), (r"phases/phase_\*\.nrrd", make_phases)]
# The names the README's Python block uses without making them: a CT-like ball in air, in HU.
PYTHON_PRELUDE = """\
import numpy as np
_r = np.linalg.norm(np.mgrid[-24:24, -24:24, -24:24] + 0.5, axis=0)
array = np.where(_r < 16, 1000, -1000).astype(np.int16)  # [z, y, x]
"""


# ---------------------------------------------------------------- running
def lay_out():
    shutil.rmtree(WORK, ignore_errors=True)
    (WORK / "bin").mkdir(parents=True)
    (WORK / "bin" / "isocast").symlink_to(BUILD / "bin" / "isocast")
    scaled = WORK / "bin" / "isocast-scaled"
    scaled.write_text(SCALED_ISOCAST.format(test=str(pathlib.Path(__file__).resolve()),
                                            bin=str(BUILD / "bin" / "isocast")))
    scaled.chmod(0o755)
    (WORK / "build").symlink_to(BUILD)
    (WORK / "data").symlink_to(DATA)
    for d in ("scripts", "bench"):
        (WORK / d).symlink_to(SOURCE / d)
    (WORK / "docs").mkdir()  # written to (bench --page docs/results.md), so not a link
    for f in (SOURCE / "docs").glob("*.py"):
        (WORK / "docs" / f.name).symlink_to(f)


results = []  # (command, status, seconds, output)


def run(command, label=None, python_source=None, env=None):
    start = time.monotonic()
    ENV = dict(os.environ, PATH=f"{WORK / 'bin'}:{os.environ.get('PATH', '/usr/bin:/bin')}",
               MPLBACKEND="Agg", **(env or {}))
    try:
        if python_source is None:
            p = subprocess.run(["bash", "-c", command], cwd=WORK, env=ENV, text=True,
                               stdout=subprocess.PIPE, stderr=subprocess.STDOUT, timeout=300)
        else:
            env = dict(ENV, PYTHONPATH=str(BUILD / "python"))
            p = subprocess.run(["/usr/bin/python3", "-c", python_source], cwd=WORK, env=env,
                               text=True, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                               timeout=300)
        status, output = ("passed" if p.returncode == 0 else f"failed (exit {p.returncode})",
                          p.stdout)
    except subprocess.TimeoutExpired as e:
        status, output = "failed (over 300 s)", e.stdout or ""
    seconds = time.monotonic() - start
    results.append((label or command, status, seconds, output))
    print(f"{status:18} {seconds:6.1f} s  {label or command}", flush=True)


def not_run(command, rules=NOT_RUN):
    return next((why for pattern, why in rules if re.search(pattern, command)), None)


def main():
    global SOURCE, BUILD, WORK, DATA
    SOURCE, BUILD, WORK = (pathlib.Path(p).resolve() for p in sys.argv[1:4])
    DATA = pathlib.Path(os.environ.get("ISOCAST_DATA_DIR", SOURCE / "data"))
    if not (DATA / "ct" / "cranium.nrrd").exists():
        print(f"docs_commands_test: skipped: no sample data in {DATA} (scripts/fetch_data.sh)")
        return 77
    lay_out()
    shell, python, skipped = readme_commands()
    bench = [c for b in benchmark_commands() for c in expand_optional(b)]
    gl = subprocess.run([str(BUILD / "bin" / "isocast"), "render", "--backend", "gl", "--size",
                         "8x8", "--out", str(WORK / "gl_probe.png")], capture_output=True,
                        text=True)
    no_gl = None if gl.returncode == 0 else "no GL here: " + gl.stderr.strip()
    no_python = (None if list((BUILD / "python" / "isocast").glob("_isocast*.so")) else
                 "this build has no Python module (ISOCAST_BUILD_PYTHON=OFF)")

    def attempt(command, label=None, names=False, env=None):
        command = re.sub(r" \.\.\.$", "", command)  # a trailing `...`: the options left out
        why = ((names and not_run(command, NAMES)) or not_run(command) or
               (no_gl if "--backend gl" in command else None) or
               (no_python if "PYTHONPATH=build/python" in command else None))
        if why:
            skipped.append((label or command, why))
            return
        for pattern, make in INPUTS:
            if re.search(pattern, command):
                make(command)
        run(command, label, env=env)

    print("README.md, as written:")
    for c in shell:
        attempt(c)
    for i, block in enumerate(python):
        label = f"README.md's Python block {i + 1}"
        if no_python:
            skipped.append((label, no_python))
        else:
            run(None, label, PYTHON_PRELUDE + block)
    print("docs/benchmarks.md, scaled down (SCALE):")
    for c in bench:
        if not_run(c, NAMES) or not_run(c):  # judged as the text gives it, before SCALE
            attempt(c, names=True)
            continue
        small = scale(c)
        attempt(small, c if small == c else f"{c}  ->  {small}",
                env={"ISOCAST_BIN": str(WORK / "bin" / "isocast-scaled")})

    print("\nnot run here:")
    for c, why in skipped:
        print(f"  {c}\n      {why}")
    failed = [r for r in results if r[1] != "passed"]
    for command, status, _, output in failed:
        print(f"\nFAILED: {command}\n  {status}; its output:\n{output[-4000:]}")
    if not no_python and not any("python_example.py" in r[0] for r in results):
        print("\nFAILED: docs/python_example.py did not run (the README's command for it is gone)")
        failed.append(None)
    print(f"\n{sum(r[2] for r in results):.0f} s in all")
    print(f"docs: {len(results) - len([f for f in failed if f])} passed, {len(failed)} failed, "
          f"{len(skipped)} skipped")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
