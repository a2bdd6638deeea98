#!/usr/bin/env bash
# The benchmarks behind docs/benchmarks.md (never part of the tests): builds with the bench
# programs, then writes tables (Markdown), CSV and plots to out/bench/. Long: about 30 minutes
# on 2 cores. Pass names to run only some: baseline memory twopass gl adaptive.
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

if run baseline; then  # issue 2: baseline samples and ms, 1 and 2 threads
  $bin/render_bench baseline --reps 3 --csv $out/baseline.csv | tee $out/baseline.md
fi
if run memory; then  # issue 2: peak memory on the largest sample
  for m in baseline "twopass --n 5"; do
    /usr/bin/time -v $bin/isocast render --backend cpu --volume data/mri/ch2better.nii.gz --iso 60 \
      --size 1024x1024 --method $m --out $out/memory.png 2>&1 |
      grep -E 'samples|Maximum resident' | tee -a $out/memory.txt
  done
fi
if run twopass; then  # issue 3: two-pass against n, five models, two sizes, three views
  $bin/render_bench twopass --reps 3 --csv $out/twopass.csv > $out/twopass.md
  python3 scripts/summarize_twopass.py $out/twopass.csv > $out/twopass_summary.md
fi
if run gl; then  # issue 4: the GL backend here (llvmpipe), 1024x1024
  $bin/gl_bench --size 1024x1024 --reps 1 --warmup 1 --csv $out/gl.csv | tee $out/gl.md
fi
if run adaptive; then  # issue 5: fixed n against the controller over frame sequences
  $bin/adaptive_bench --size 256 --frames 24 --csv $out/adaptive.csv | tee $out/adaptive.md
  $bin/isocast sequence --backend cpu --volume data/ct/cranium.nrrd --iso=-400 --kind orbit \
    --frames 72 --size 512x512 --csv $out/orbit_ct_skin.csv --json $out/orbit_ct_skin.json
  /usr/bin/python3 scripts/plot_sequence.py $out/orbit_ct_skin.csv $out/orbit_ct_skin.png \
    --title "CT head skin, orbit of 72 frames, --n auto"
fi
echo "bench.sh: results in $PWD/$out/"
