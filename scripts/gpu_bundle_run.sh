#!/usr/bin/env bash
# run.sh of the GPU bundle (made by scripts/gpu_bundle.sh, which copies this file into it).
# Runs on the GPU machine, from the bundle alone: prints the machine, the GPU and the GL
# renderer, runs the GL parity tests, then `isocast bench` with bench/manifests/gpu.json on
# --backend gl and the same frames on --backend cpu (all cores), and leaves in $OUT at most 8
# files, each well under 16 MiB:
#   summary.md      the machine, card, driver, GL renderer, the parity tests, every step's time,
#                   and Table 1 and the scaling tables for GL and for the CPU
#   run.log         everything the steps printed (trimmed to its last 4 MiB)
#   gl_parity.log   the gtest output of the GL parity tests
#   results_gl.csv, results_cpu.csv   Table 1's rows (isocast bench's results.csv)
#   nvidia-smi.txt  `nvidia-smi -q`, when there is one
#   bench.tar.gz    every output of every bench run (JSON, CSV, table1.md, the results page,
#                   the image sheets), as isocast bench wrote them
#
#   OUT=DIR bash run.sh [--quick | --full | --smoke | --probe] [--no-tests] [--no-cpu] [--no-gl]
#
# --full (default): gpu.json as it is, sized to end within 8 minutes (every step has its own
# timeout); --quick: the same models at n = 1, 2, 5, 10 and auto, 2 repetitions, within 3
# minutes; --smoke: a GL render and the GL tests that take a second, the bench on the CPU at
# 32x32 (the clean-environment check on llvmpipe, seconds);
# --probe: the machine and the GL renderer only. Exits 0 when every step that ran passed, 1
# otherwise (the summary says which); each step is reported, a failed one does not stop the next.
# ISOCAST_BUNDLE_LOADER=native|cxx|glibc forces how the binaries are loaded (default: the first
# that starts: the machine's C and C++ runtimes, then the bundle's libstdc++, then the bundle's
# glibc and its loader).
set -uo pipefail
export PATH=${PATH:-/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin}
export LC_ALL=C
B=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
mode=full tests=1 cpu=1 gl=1
while [[ $# -gt 0 ]]; do
  case "$1" in
    --full|--quick|--smoke|--probe) mode=${1#--}; shift ;;
    --no-tests) tests=0; shift ;;
    --no-cpu) cpu=0; shift ;;
    --no-gl) gl=0; shift ;;
    -h|--help) sed -n '2,28p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "run.sh: unknown option $1" >&2; exit 2 ;;
  esac
done
# Budget (s) and each step's timeout: probe, parity tests, GL Table 1, GL scaling, CPU Table 1,
# CPU scaling. The steps' timeouts add up to the budget; most end well before theirs.
case $mode in
  full)  budget=480 caps=(30 90 100 60 140 60) manifest=gpu scaling=gpu_scaling ;;
  quick) budget=180 caps=(20 35 40 20 45 20) manifest=gpu_quick scaling=gpu_quick_scaling ;;
  smoke) budget=120 caps=(40 40 0 0 20 20) manifest=gpu_smoke scaling=gpu_smoke_scaling ;;
  probe) budget=60 caps=(45 0 0 0 0 0) tests=0 cpu=0 gl=0 ;;
esac
OUT=${OUT:-$B/out}
mkdir -p "$OUT" && OUT=$(cd "$OUT" && pwd) || { echo "run.sh: cannot write OUT=$OUT" >&2; exit 2; }
work=$(mktemp -d "${TMPDIR:-/tmp}/isocast_gpu.XXXXXX")
mkdir -p "$work/logs" "$work/tmp" "$work/bench"
log=$OUT/run.log
: > "$log"
t0=$SECONDS
failures=0
steps_md=""
say() { echo "$*" | tee -a "$log"; }
left() { echo $((budget - (SECONDS - t0))); }

# step NAME CAP COMMAND...: runs it under `timeout` (CAP seconds, less if the budget is
# nearly spent), its output in logs/NAME.log and run.log; records the outcome.
step() {
  local name=$1 cap=$2 t rc start=$SECONDS status
  shift 2
  t=$(( cap < $(left) - 5 ? cap : $(left) - 5 ))
  if [[ $t -lt 5 ]]; then
    say "== $name: skipped, the budget is spent"
    steps_md+="| $name | skipped (budget spent) | 0 |"$'\n'
    failures=$((failures + 1))
    return 1
  fi
  say "== $name (timeout ${t}s): $*"
  ( cd "$B" && timeout -k 5 "$t" "$@" ) > "$work/logs/$name.log" 2>&1
  rc=$?
  tail -c 262144 "$work/logs/$name.log" >> "$log"
  case $rc in
    0) status=ok ;;
    124|137) status="TIMED OUT after ${t}s" ;;
    *) status="FAILED (exit $rc)" ;;
  esac
  [[ $rc == 0 ]] || failures=$((failures + 1))
  say "== $name: $status in $((SECONDS - start))s"
  steps_md+="| $name | $status | $((SECONDS - start)) |"$'\n'
  return $rc
}

# --- the machine ----------------------------------------------------------------------------
{
  echo "# isocast GPU bundle, run.sh --$mode, $(date -u +%FT%TZ)"
  sed -n '1,4p' "$B/BUNDLE.txt" 2>/dev/null
  echo "host: $(uname -srm); $(. /etc/os-release 2>/dev/null && echo "$PRETTY_NAME");" \
    "$(ldd --version 2>/dev/null | head -1)"
  echo "cpu: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ //'), $(nproc) threads;" \
    "memory $(awk '/MemTotal/ {printf "%.1f GiB", $2 / 1048576}' /proc/meminfo)"
} | tee -a "$log"
gpu="(no nvidia-smi)"
if command -v nvidia-smi >/dev/null; then
  gpu=$(timeout 30 nvidia-smi --query-gpu=name,driver_version,memory.total,clocks.max.sm \
          --format=csv,noheader 2>&1 | head -4)
  timeout 30 nvidia-smi -q > "$OUT/nvidia-smi.txt" 2>&1
  timeout 30 nvidia-smi >> "$log" 2>&1
fi
say "gpu: $gpu"

# --- the loader: bundle first, then what the machine had, then NVIDIA's driver folders ----
libpath=$B/lib${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}
for d in /usr/local/nvidia/lib64 /usr/local/nvidia/lib; do
  [[ -d $d && ":$libpath:" != *":$d:"* ]] && libpath+=":$d"
done
# The EGL vendor (the driver's ICD): GLVND's default folders, else NVIDIA's file where the
# driver is mounted (/usr/local/nvidia/...), else a file of our own naming libEGL_nvidia.so.0.
egl_vendor="default ($(ls /etc/glvnd/egl_vendor.d /usr/share/glvnd/egl_vendor.d 2>/dev/null |
                        grep '\.json$' | tr '\n' ' '))"
if [[ -n ${__EGL_VENDOR_LIBRARY_FILENAMES:-} ]]; then
  egl_vendor="__EGL_VENDOR_LIBRARY_FILENAMES=$__EGL_VENDOR_LIBRARY_FILENAMES (given)"
elif ! compgen -G '/etc/glvnd/egl_vendor.d/*nvidia*.json' >/dev/null &&
     ! compgen -G '/usr/share/glvnd/egl_vendor.d/*nvidia*.json' >/dev/null; then
  for f in /usr/local/nvidia/share/glvnd/egl_vendor.d/*nvidia*.json \
           /usr/local/share/glvnd/egl_vendor.d/*nvidia*.json \
           /usr/lib/x86_64-linux-gnu/nvidia/*/egl_vendor.d/*nvidia*.json; do
    [[ -f $f ]] && { export __EGL_VENDOR_LIBRARY_FILENAMES=$f; break; }
  done
  if [[ -z ${__EGL_VENDOR_LIBRARY_FILENAMES:-} ]]; then
    nv=
    IFS=: read -ra dirs <<< "$libpath"
    for d in "${dirs[@]}"; do [[ -e $d/libEGL_nvidia.so.0 ]] && { nv=$d/libEGL_nvidia.so.0; break; }; done
    [[ -n $nv ]] || nv=$(ldconfig -p 2>/dev/null | awk '$1 == "libEGL_nvidia.so.0" { print $NF; exit }')
    if [[ -n $nv ]]; then
      printf '{"file_format_version": "1.0.0", "ICD": {"library_path": "%s"}}\n' "$nv" \
        > "$work/10_nvidia.json"
      export __EGL_VENDOR_LIBRARY_FILENAMES=$work/10_nvidia.json
    fi
  fi
  [[ -z ${__EGL_VENDOR_LIBRARY_FILENAMES:-} ]] ||
    egl_vendor="__EGL_VENDOR_LIBRARY_FILENAMES=$__EGL_VENDOR_LIBRARY_FILENAMES"
fi
say "egl vendor: $egl_vendor"
say "nvidia libraries: $( (ldconfig -p 2>/dev/null | grep -o 'libEGL_nvidia[^ ]*\|libnvidia-eglcore[^ ]*\|libcuda\.so[^ ]*';
  ls /usr/local/nvidia/lib64 2>/dev/null | grep -E 'libEGL_nvidia|eglcore') | sort -u | tr '\n' ' ')"

# How the binaries start: the machine's glibc and libstdc++ (native), the bundle's libstdc++
# (cxx), or the bundle's glibc through its own loader (glibc; never on LD_LIBRARY_PATH, where
# it would break the machine's own programs).
runner_for() {
  case $1 in
    native) runner=(env "LD_LIBRARY_PATH=$libpath") ;;
    cxx) runner=(env "LD_LIBRARY_PATH=$B/lib:$B/lib/cxx:$libpath") ;;
    glibc) runner=("$B/lib/glibc/ld-linux-x86-64.so.2" --library-path
                   "$B/lib:$B/lib/glibc:$B/lib/cxx:$libpath") ;;
  esac
}
loader=${ISOCAST_BUNDLE_LOADER:-}
if [[ -n $loader ]]; then
  runner_for "$loader"
else
  for loader in native cxx glibc; do
    runner_for "$loader"
    "${runner[@]}" "$B/bin/isocast" --help > /dev/null 2> "$work/loader_$loader.err" && break
    say "loader $loader: $(head -2 "$work/loader_$loader.err" | tr '\n' ' ')"
  done
fi
say "loader: $loader"
isocast=("${runner[@]}" "$B/bin/isocast")

# --- the GL renderer --------------------------------------------------------------------
renderer="(none)"
gl_ok=0
# (The baseline: llvmpipe compiles its kernel in a second or two, two-pass's in 15 or more.)
if step gl_probe "${caps[0]}" "${isocast[@]}" render --backend gl --volume builtin:sphere \
     --builtin-size 16 --size 32x32 --method baseline --out "$work/probe.png" \
     --stats "$work/probe.json"; then
  gl_ok=1
  renderer=$(sed -n 's/^ *"renderer": "\(.*\)",\{0,1\}$/\1/p' "$work/probe.json" | head -1)
else
  renderer="(none: $(grep -m1 -i 'error' "$work/logs/gl_probe.log" || tail -1 "$work/logs/gl_probe.log"))"
  say "GL: no context; the GL steps are skipped"
fi
say "GL renderer and version: $renderer"
software=0
[[ $renderer =~ llvmpipe|softpipe|swrast|SwiftShader|software ]] && software=1
[[ $software == 0 || $mode == smoke ]] ||
  say "WARNING: the GL renderer is a software rasterizer, not a GPU"

# --- the GL parity tests ------------------------------------------------------------------
parity="not run"
if [[ $tests == 1 && $gl_ok == 1 && -x $B/bin/isocast_tests ]]; then
  # Those that run the CLI find it at its build path, not here: left out. --smoke: the two
  # suites that take a context and compile the shaders in a second on llvmpipe.
  filter='Gl*.*:Builtins/GlEveryBuiltin.*:-GlCli.*:GlBricks.TheCliForcesABrickSizeAndTheStatsCountTheBricks'
  [[ $mode != smoke ]] || filter='GlSettings.*:GlShaders.*'
  step gl_parity "${caps[1]}" env ISOCAST_DATA_DIR="$B/data" TMPDIR="$work/tmp" \
    "${runner[@]}" "$B/bin/isocast_tests" --gtest_filter="$filter" --gtest_color=no
  cp "$work/logs/gl_parity.log" "$OUT/gl_parity.log"
  p=$(grep -o '^\[  PASSED  \] [0-9]*' "$work/logs/gl_parity.log" | grep -o '[0-9]*$')
  s=$(grep -o '^\[  SKIPPED \] [0-9]* test' "$work/logs/gl_parity.log" | grep -o '[0-9]*' | head -1)
  f=$(grep -o '^\[  FAILED  \] [0-9]* test' "$work/logs/gl_parity.log" | grep -o '[0-9]*' | head -1)
  parity="${p:-0} passed, ${f:-0} failed, ${s:-0} skipped"
  [[ -n $p || -n $f ]] || parity="did not finish (see gl_parity.log)"
  [[ ${s:-0} == 0 ]] || parity+=" (skipped: $(sed -n 's/^\[  SKIPPED \] \([A-Za-z][^ ]*\).*/\1/p' \
                                   "$work/logs/gl_parity.log" | sort -u | head -5 | tr '\n' ' '))"
elif [[ $tests == 1 && $gl_ok == 1 ]]; then
  parity="not run: the bundle has no bin/isocast_tests"
fi
say "GL parity tests: $parity"

# --- the benchmark ------------------------------------------------------------------------
bench() { # name, cap (0: not in this mode), backend, manifest, extra arguments
  local name=$1 cap=$2 backend=$3 m=$4
  shift 4
  [[ $cap -gt 0 ]] || { steps_md+="| $name | not in --$mode | 0 |"$'\n'; return 0; }
  step "$name" "$cap" "${isocast[@]}" bench --manifest "manifests/$m.json" --backend "$backend" \
    --threads 0 --no-peers --no-plots --out "$work/bench/$name" "$@"
}
if [[ $gl == 1 && $gl_ok == 1 ]]; then
  # (Not in --smoke: llvmpipe takes a minute to compile the bench's kernels.)
  bench gl "${caps[2]}" gl "$manifest" --no-scaling --page "$work/bench/gl/page/results.md"
  bench gl_scaling "${caps[3]}" gl "$scaling"
fi
if [[ $cpu == 1 ]]; then
  bench cpu "${caps[4]}" cpu "$manifest" --no-scaling --page "$work/bench/cpu/page/results.md"
  bench cpu_scaling "${caps[5]}" cpu "$scaling"
fi

# --- what comes back ----------------------------------------------------------------------
for b in gl cpu; do
  [[ -f $work/bench/$b/results.csv ]] && cp "$work/bench/$b/results.csv" "$OUT/results_$b.csv"
done
section() { # title, table1.md
  echo; echo "## $1"; echo
  if [[ -f $2 ]]; then sed 's/^## /### /' "$2"; else echo "(none: the step did not finish, see run.log)"; fi
}
title="${renderer:0:80} (no nvidia-smi)"
command -v nvidia-smi >/dev/null && title=$(echo "$gpu" | head -1 | cut -d, -f1-2)
{
  echo "# isocast GPU benchmark: $title"
  echo
  echo "- run: \`run.sh --$mode\`, $(date -u +%FT%TZ), $((SECONDS - t0)) s of a $budget s budget"
  echo "- bundle: $(sed -n '2p' "$B/BUNDLE.txt" 2>/dev/null)"
  echo "- host: $(uname -sr), $(. /etc/os-release 2>/dev/null && echo "$PRETTY_NAME"), $(ldd --version 2>/dev/null | head -1 | awk '{print "glibc " $NF}'), loader $loader"
  echo "- cpu: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ //'), $(nproc) threads"
  echo "- gpu (nvidia-smi: name, driver, memory, max SM clock): $gpu"
  echo "- GL renderer and version: $renderer$([[ $software == 1 ]] && echo ' (**software, not a GPU**)')"
  echo "- EGL vendor: $egl_vendor"
  echo "- GL parity tests: $parity"
  echo
  echo "| step | outcome | seconds |"
  echo "|---|---|---|"
  printf '%s' "$steps_md"
  if [[ $gl == 1 || $cpu == 1 ]]; then
    section "GL backend: Table 1" "$work/bench/gl/table1.md"
    section "GL backend: scaling" "$work/bench/gl_scaling/table1.md"
    section "CPU backend ($(nproc) threads): Table 1" "$work/bench/cpu/table1.md"
    section "CPU backend ($(nproc) threads): scaling" "$work/bench/cpu_scaling/table1.md"
  fi
} > "$OUT/summary.md"
if [[ -n $(ls -A "$work/bench") ]]; then
  cp "$work/probe.json" "$work/bench/" 2>/dev/null
  cp -r "$B/manifests" "$work/bench/"
  tar -C "$work" -czf "$OUT/bench.tar.gz" bench
  if [[ $(stat -c %s "$OUT/bench.tar.gz") -gt $((15 * 1048576)) ]]; then
    say "bench.tar.gz is over 15 MiB: packed again without the images"
    tar -C "$work" -czf "$OUT/bench.tar.gz" --exclude='*.png' bench
  fi
fi
say "run.sh --$mode: $failures failed step(s), $((SECONDS - t0)) s; wrote $OUT:"
ls -l "$OUT" | tail -n +2 | tee -a "$log"
# Each file must come back: at most 8, each under 16 MiB.
if [[ $(stat -c %s "$log") -gt $((4 * 1048576)) ]]; then
  tail -c $((4 * 1048576)) "$log" > "$work/log" && mv "$work/log" "$log"
fi
[[ $(find "$OUT" -type f | wc -l) -le 8 ]] || echo "WARNING: more than 8 files in $OUT" | tee -a "$log"
echo
sed '/^## /,$d' "$OUT/summary.md"
rm -rf "$work"
[[ $failures == 0 ]]
