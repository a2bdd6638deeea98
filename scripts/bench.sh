#!/usr/bin/env bash
# The benchmarks behind docs/benchmarks.md and docs/results.md (never part of the tests): builds
# with the bench programs, then writes tables (Markdown), CSV and plots to out/bench/. Long:
# about 30 minutes on 2 cores. Pass names to run only some: baseline memory suite-quick suite
# adaptive micro. `suite` is `isocast bench` with bench/manifests/full.json (under 15 minutes here),
# which also regenerates docs/results.md; `suite-quick` the quick manifest (under 2 minutes).
# ISOCAST_BUILD_DIR picks the build folder (default build).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
build=${ISOCAST_BUILD_DIR:-build}
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DISOCAST_BUILD_BENCHMARKS=ON > /dev/null
cmake --build "$build" -j2
out=out/bench
mkdir -p "$out"
bin=$build/bin
selected=" $* "
run() { [[ $selected == "  " || $selected == *" $1 "* ]]; }  # no names: run everything

if run baseline; then  # baseline samples and ms, 1 and 2 threads
  $bin/render_bench --reps 3 --csv $out/baseline.csv | tee $out/baseline.md
fi
if run memory; then  # peak memory on the largest sample
  for m in baseline "twopass --n 5"; do
    /usr/bin/time -v $bin/isocast render --backend cpu --volume data/mri/ch2better.nii.gz --iso 60 \
      --size 1024x1024 --method $m --out $out/memory.png 2>&1 |
      grep -E 'samples|Maximum resident' | tee -a $out/memory.txt
  done
fi
if run suite-quick; then  # the suite, quick manifest
  $bin/isocast bench --manifest bench/manifests/quick.json --out $out/quick | tee $out/quick.md
fi
if run suite; then  # the suite, full manifest (the VTK peers when python3-vtk9 is there)
  $bin/isocast bench --manifest bench/manifests/full.json --out $out/full --page docs/results.md \
    | tee $out/full.md
fi
if run adaptive; then  # fixed n against the controller over frame sequences
  $bin/adaptive_bench --size 512 --frames 24 --csv $out/adaptive.csv \
    --frames-csv $out/adaptive_frames.csv | tee $out/adaptive.md
  $bin/isocast sequence --backend cpu --volume data/ct/cranium.nrrd --iso=-400 --kind orbit \
    --frames 72 --size 512x512 --csv $out/orbit_ct_skin.csv --json $out/orbit_ct_skin.json
  /usr/bin/python3 scripts/plot_sequence.py $out/orbit_ct_skin.csv $out/orbit_ct_skin.png \
    --title "CT head skin, orbit of 72 frames, --n auto"
fi
if run micro; then  # Google Benchmark micro-benchmarks of the CPU kernels
  $bin/micro_bench --benchmark_repetitions=3 --benchmark_report_aggregates_only=true \
    --benchmark_out=$out/micro.json --benchmark_out_format=json | tee $out/micro.txt
fi
echo "bench.sh: results in $PWD/$out/"
