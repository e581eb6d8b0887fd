#!/usr/bin/env bash
# The sanitizer job (docs/reliability.md): builds build-asan with clang under ASan + UBSan,
# runs ctest there (any sanitizer report fails it), then each fuzz target for a short while
# over its corpus. Run after scripts/setup.sh, which installs the project's own packages;
# this installs only what it adds (clang, its runtimes, llvm-symbolizer).
#   PTN_FUZZ_SECONDS   seconds per fuzz target (default 5)
#   PTN_FUZZ_SEED      libFuzzer's seed (default 1: CI makes the same inputs each run, so a
#                      submission fails only on what it changed; 0 draws a new seed)
set -euo pipefail
cd "$(dirname "$0")/.."
build=build-asan
fuzz_seconds=${PTN_FUZZ_SECONDS:-5}
fuzz_seed=${PTN_FUZZ_SEED:-1}

scripts/install-packages.sh clang libclang-rt-14-dev llvm

# A unity build (the libraries' and programs' sources compiled in batches; never the test
# binaries): 261 s instead of 338 s on 2 cores. Without MPI: this is the build that checks
# everything works without it (scripts/test.sh runs the MPI tests). The README's build, scripts/test.sh, compiles
# every file alone, so a file that leans on another's includes still fails CI there.
CC=clang CXX=clang++ cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DPTN_SANITIZE=ON -DPTN_WERROR=ON -DPTN_BUILD_BENCHMARKS=OFF \
  -DCMAKE_UNITY_BUILD=ON -DPTN_MPI=OFF
cmake --build "$build" -j"$(nproc)"

# ctest sets the sanitizers' options itself (cmake/Sanitize.cmake); reports land in files.
# Left out, to keep CI within its time: kill_resume, kill_resume_pretrain, ptn_train_learns and
# experiments_tiny, minutes of training each under ASan, whose point is crash safety, learning
# and the experiment scripts (the programs' code they run is run under the sanitizers by
# ptn_train_resume, ptn_pretrain_cli, ptn_eval_predict_cli and bad_input); and the kernel tests of the tiled, columns and storage-buffer GEMM builds, which
# run the lanes tests' host code again (under these limits tiled falls back to lanes).
# The limits of a small real device (docs/reliability.md, Device limits): scripts/test.sh
# tests with the device's own, this run with these.
export PTN_LIMITS=workgroup_count=65535,storage_buffer_range=64M,shared_memory=16K,invocations=128
status=0
skip='^(kill_resume|kill_resume_pretrain|ptn_train_learns|experiments_tiny)$|(WithTiled|WithColumns|FromStorageBuffers)$'
ctest --test-dir "$build" -j"$(nproc)" --output-on-failure -E "$skip" || status=1
reports=("$build"/sanitizer-reports/*)
if [ -e "${reports[0]}" ]; then
  echo "sanitizer reports (${#reports[@]}):"
  for r in "${reports[@]}"; do echo "== $r"; head -n 40 "$r"; done
  status=1
fi
[ "$status" -eq 0 ] || { echo "sanitizer tests failed"; exit 1; }

# Each fuzz target, from its corpus; new inputs go to a scratch folder, crashes to fuzz-artifacts/.
export ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
artifacts=$build/fuzz-artifacts
mkdir -p "$artifacts"
for target in "$build"/tests/fuzz/*_fuzz; do
  name=$(basename "$target" _fuzz)
  scratch=$(mktemp -d)
  echo "fuzzing $name for ${fuzz_seconds}s, seed $fuzz_seed"
  if ! "$target" -seed="$fuzz_seed" -max_total_time="$fuzz_seconds" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
      -artifact_prefix="$artifacts/$name-" "$scratch" "tests/fuzz/corpus/$name" 2>"$build/fuzz-$name.log"; then
    tail -n 60 "$build/fuzz-$name.log"
    echo "fuzz target $name failed: the input is in $artifacts; add it to tests/fuzz/corpus/$name and fix the parser"
    status=1
  fi
  grep -h "stat::number_of_executed_units" "$build/fuzz-$name.log" || true
  rm -rf "$scratch"
done
exit "$status"
