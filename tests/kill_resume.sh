#!/usr/bin/env bash
# kill_resume.sh PTN_DATA PROGRAM PTN_CHECK_RUN [SEED]: crash safety of ptn-train or
# ptn-pretrain (PROGRAM, told apart by its name; the curriculum 1,2 for ptn-pretrain).
#  1. SIGKILL at seeded random moments (during start-up, between steps, and inside a checkpoint
#     write, caught by watching for its temporary file), each time resumed with --resume: every
#     checkpoint on disk reads back after every kill (PTN_CHECK_RUN), no resume has to skip a
#     broken one, and the final checkpoint is byte-identical to an uninterrupted run's.
#  2. SIGINT and SIGTERM: the trainer writes a checkpoint at the step reached, says so, exits
#     with status 130, and the run resumes to the uninterrupted result.
set -euo pipefail
data=$1 train=$2 check=$3 seed=${4:-6}
rounds=12 steps=40  # a round keeps 0 to 3 steps, about 1.5: no round can finish the run
dir=$(mktemp -d)
pid=
trap '[ -n "$pid" ] && kill -KILL "$pid" 2>/dev/null; rm -rf "$dir"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

"$data" synth --count 4 --views 4 --test-share 0 --threads 1 --out "$dir/d" >/dev/null 2>&1
# f_dim 4: 1.8 MB checkpoints, written and fsynced in milliseconds: long enough to be caught
# in the middle by a 2 ms poll, small enough for 40 steps in about 10 s.
# run_steps N: the options for a run of N steps in all; resume_steps N: a resume's.
if [ "$(basename "$train")" = ptn-pretrain ]; then
  opts=(--data "$dir/d" --f-dim 4 --curriculum 1,2 --batches 2,2 --seed 5 --log-every 1)
  run_steps() { echo "--steps $(($1 / 2))"; }  # per stage
  resume_steps() { :; }                        # the stored curriculum
else
  opts=(--data "$dir/d" --f-dim 4 --batch 2 --views 0,1,2,3 --seed 5 --eval-every 0 --log-every 1)
  run_steps() { echo "--steps $1"; }
  resume_steps() { echo "--steps $1"; }
fi

# A pause without a fork: read from a FIFO nobody writes, with a timeout.
mkfifo "$dir/never"
exec 9<>"$dir/never"
pause() { read -r -t "$1" -u 9 || true; }
shopt -s nullglob
# count RUN: sets n_ckpt to the number of checkpoints in RUN (no fork: polled every few ms).
count() { local f=("$1"/step-*.safetensors); n_ckpt=${#f[@]}; }
# fresh_tmp RUN: true when a checkpoint's temporary file newer than $dir/launched exists: one
# this round's trainer made (a kill leaves one behind until that step is written again).
fresh_tmp() { local f; for f in "$1"/*.safetensors.tmp; do [ "$f" -nt "$dir/launched" ] && return 0; done; return 1; }
# wait_for N: until this round's trainer has written N new checkpoints (or ended).
wait_for() { while kill -0 "$pid" 2>/dev/null && count "$run" && [ "$n_ckpt" -lt $((before + $1)) ]; do pause 0.005; done; }
# logged FILE: the number of step lines in a log.jsonl, 0 when there is none yet.
logged() { local n; n=$(grep -c '"step"' "$1" 2>/dev/null) || true; echo "${n:-0}"; }

"$train" "${opts[@]}" $(run_steps "$steps") --checkpoint-every 1 --out "$dir/ref" >/dev/null 2>&1 || fail "uninterrupted run failed"
final=$(printf 'step-%08d.safetensors' "$steps")

# --- 1. SIGKILL and resume ----------------------------------------------------------------
RANDOM=$seed
echo "kill schedule from seed $seed (the fourth argument)"
run=$dir/run kills=0 mid_write=0
for round in $(seq "$rounds"); do
  count "$run"
  before=$n_ckpt
  if [ "$before" -eq 0 ]; then cmd=("$train" "${opts[@]}" $(run_steps "$steps") --checkpoint-every 1 --out "$run")
  else cmd=("$train" --resume "$run" $(resume_steps "$steps")); fi
  kinds=(startup steps write)
  kind=${kinds[RANDOM % 3]}
  touch "$dir/launched"
  pause 0.01  # the trainer's files must be newer than the stamp, even on a coarse clock
  "${cmd[@]}" >"$dir/out" 2>"$dir/err" &
  pid=$!
  case $kind in
    startup)  # a random moment before the first new checkpoint: loading, building, the log rewrite
      ms=$((RANDOM % 3000))
      for ((t = 0; t < ms; t += 5)); do
        kill -0 "$pid" 2>/dev/null && count "$run" && [ "$n_ckpt" -eq "$before" ] || break
        pause 0.005
      done
      what="$t ms after the start" ;;
    steps)  # a random moment of the step after 1 or 2 new checkpoints
      n=$((1 + RANDOM % 2)) ms=$((RANDOM % 150))
      wait_for "$n"
      pause "$(printf '0.%03d' "$ms")"
      what="$ms ms after $n new checkpoints" ;;
    write)  # as soon as the next checkpoint write shows (polled every 2 ms): its temporary file,
      # or its final name for a writer that (wrongly) writes in place
      n=$((RANDOM % 2))
      wait_for "$n"
      while kill -0 "$pid" 2>/dev/null && ! fresh_tmp "$run" && count "$run" && [ "$n_ckpt" -le $((before + n)) ]; do
        pause 0.002
      done
      what="when a checkpoint write began, after $n new checkpoints" ;;
  esac
  kill -KILL "$pid" 2>/dev/null || true
  status=0
  wait "$pid" 2>/dev/null || status=$?
  pid=
  [ "$status" -eq 137 ] ||
    fail "round $round: the trainer ended with status $status before the kill (too few --steps?): $(tail -2 "$dir/err")"
  grep -q '^warning:' "$dir/err" && fail "round $round: the resume skipped a checkpoint: $(grep '^warning' "$dir/err")"
  kills=$((kills + 1))
  left=
  fresh_tmp "$run" && left=$(cd "$run" && echo *.safetensors.tmp) && mid_write=$((mid_write + 1))
  on_disk=$("$check" "$run" 2>&1) || fail "round $round: after the kill: $(grep -v '^step-' <<<"$on_disk")"
  newest=$(tail -1 <<<"$on_disk")
  count "$run"
  printf 'round %2d: SIGKILL %-7s %-52s -> %2d checkpoints, all readable, newest %s%s\n' "$round" "$kind" "($what)" \
    "$n_ckpt" "${newest:-none}" "${left:+; killed mid-write: $left left}"
done
"$train" --resume "$run" $(resume_steps "$steps") >"$dir/out" 2>"$dir/err" || fail "the last resume failed: $(cat "$dir/err")"
grep -q '^warning:' "$dir/err" && fail "the last resume skipped a checkpoint: $(grep '^warning' "$dir/err")"
cmp "$dir/ref/$final" "$run/$final" || fail "the killed and resumed run differs from the uninterrupted one"
left=$(cd "$run" && echo *.tmp)
[ -z "$left" ] || fail "temporary files left at the end: $left"
lines=$(logged "$run/log.jsonl")
[ "$lines" -eq "$steps" ] || fail "log.jsonl has $lines step lines, want $steps"
[ "$mid_write" -ge 2 ] || fail "only $mid_write kills landed inside a checkpoint write"
echo "$kills kills ($mid_write inside a checkpoint write), resumed each time: final checkpoint identical to the uninterrupted run's"

# --- 2. SIGINT and SIGTERM ------------------------------------------------------------------
# Checkpoints only at the end, so that the one found after the signal is the signal's.
sparse=(--checkpoint-every 1000 $(run_steps 12))
sparse_final=step-00000012.safetensors
"$train" "${opts[@]}" "${sparse[@]}" --out "$dir/ref-sparse" >/dev/null 2>&1 || fail "uninterrupted sparse run failed"
for sig in INT TERM; do
  out=$dir/sig-$sig
  "$train" "${opts[@]}" "${sparse[@]}" --out "$out" >"$dir/out" 2>"$dir/err" &
  pid=$!
  # The handler is installed before the first step: wait for two logged steps.
  while kill -0 "$pid" 2>/dev/null && [ "$(logged "$out/log.jsonl")" -lt 2 ]; do pause 0.01; done
  kill -"$sig" "$pid"
  status=0
  wait "$pid" 2>/dev/null || status=$?
  pid=
  [ "$status" -eq 130 ] || fail "SIG$sig: exit status $status, want 130: $(tail -2 "$dir/err")"
  reached=$(sed -nE 's/.*interrupted at step ([0-9]+); checkpoint written.*/\1/p' "$dir/out")
  [ -n "$reached" ] || fail "SIG$sig: no 'interrupted at step N; checkpoint written' in: $(cat "$dir/out")"
  [ "$reached" -lt 12 ] || fail "SIG$sig: the run finished ($reached steps) before the signal"
  last_logged=$(grep -o '"step":[0-9]*' "$out/log.jsonl" | tail -1 | cut -d: -f2)
  on_disk=$("$check" "$out" 2>&1) || fail "SIG$sig: $on_disk"
  [ "$on_disk" = "$(printf 'step-%08d.safetensors step %d' "$reached" "$reached")" ] ||
    fail "SIG$sig: stopped at step $reached, checkpoints: $on_disk"
  [ "$last_logged" -eq "$reached" ] || fail "SIG$sig: log ends at step $last_logged, checkpoint at $reached"
  "$train" --resume "$out" >/dev/null 2>"$dir/err" || fail "SIG$sig: resume failed: $(cat "$dir/err")"
  cmp "$dir/ref-sparse/$sparse_final" "$out/$sparse_final" || fail "SIG$sig: the resumed run differs from the uninterrupted one"
  echo "SIG$sig at step $reached: checkpoint written, exit status 130; resumed to the uninterrupted result"
done
echo ok
