#!/bin/sh
# mpi_train.sh PTN_DATA PTN_TRAIN PTN_EVAL COMPARE CHECK_RUN: data parallelism on 2 ranks
# (docs/distributed.md), all on this machine's lavapipe:
# - 2 ranks x 3 objects agree with 1 rank x 6 on the same objects within a relative L2 of
#   1e-5 (parameters and Adam's moments after 4 steps): the batch's gradient is summed as
#   3 + 3 and halved instead of summed over 6, a different rounding, which Adam's division by
#   the gradient's root mean square carries into every weight (measured: 1.4e-6);
# - two 2-rank runs are bit-identical, and a run resumes across rank counts;
# - a batch that does not divide, a rank that fails or is killed, and SIGTERM to mpirun each
#   end every rank with a message, and the checkpoints stay readable;
# - ptn-eval on 2 ranks writes the same report as on 1.
set -eu
data=$1 train=$2 eval=$3 compare=$4 check_run=$5
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1  # CI runs as root
mpi="mpirun --oversubscribe -np 2"
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
fail() { echo "$1"; [ -z "${2:-}" ] || cat "$2"; exit 1; }
"$data" synth --categories chair --count 10 --views 4 --test-share 0.2 --val-share 0.2 --out "$dir/d" >/dev/null 2>&1
some="--data $dir/d --f-dim 2 --checkpoint-every 2 --eval-every 2 --log-every 1 --lr 1e-3"
tiny="$some --batch 6"
at4=step-00000004.safetensors

"$train" $tiny --steps 4 --out "$dir/one" >"$dir/log" 2>&1 || fail "1 rank failed" "$dir/log"
$mpi "$train" $tiny --steps 4 --out "$dir/two" >"$dir/log" 2>&1 || fail "2 ranks failed" "$dir/log"
grep -q "data parallel over 2 ranks, 3 objects each" "$dir/log" || fail "no data-parallel line" "$dir/log"
grep -q "gradient exchange: " "$dir/log" || fail "no exchange figures" "$dir/log"
[ "$(grep -c '"step"' "$dir/two/log.jsonl")" -eq 4 ] || fail "rank 0 did not log every step once" "$dir/two/log.jsonl"
"$compare" "$dir/one/$at4" "$dir/two/$at4" 1e-5 || fail "2 ranks x 3 differ from 1 rank x 6"
$mpi "$train" $tiny --steps 4 --out "$dir/two-again" >"$dir/log" 2>&1 || fail "second 2-rank run failed" "$dir/log"
"$compare" "$dir/two/$at4" "$dir/two-again/$at4" || fail "two 2-rank runs differ"

# Resume across rank counts: 2 steps on one count, then to 4 on the other.
"$train" $tiny --steps 2 --out "$dir/r12" >/dev/null 2>&1 || fail "1-rank start failed"
$mpi "$train" --resume "$dir/r12" --steps 4 >"$dir/log" 2>&1 || fail "2-rank resume failed" "$dir/log"
"$compare" "$dir/one/$at4" "$dir/r12/$at4" 1e-5 || fail "1 then 2 ranks differ from 1 rank"
$mpi "$train" $tiny --steps 2 --out "$dir/r21" >/dev/null 2>&1 || fail "2-rank start failed"
"$train" --resume "$dir/r21" --steps 4 >"$dir/log" 2>&1 || fail "1-rank resume failed" "$dir/log"
"$compare" "$dir/two/$at4" "$dir/r21/$at4" 1e-5 || fail "2 then 1 rank differ from 2 ranks"

# Errors end every rank, naming the rank.
if $mpi "$train" $some --batch 5 --steps 1 --out "$dir/b5" >"$dir/log" 2>&1; then fail "--batch 5 ran on 2 ranks"; fi
grep -q "error: rank [01] of 2: --batch 5 does not divide over 2 ranks" "$dir/log" || fail "no batch error" "$dir/log"
if timeout 60 mpirun --oversubscribe -np 1 "$train" $tiny --steps 2 --out "$dir/bad" : \
  -np 1 env PTN_DEVICE=no-such-device "$train" $tiny --steps 2 --out "$dir/bad" >"$dir/log" 2>&1; then
  fail "a rank without a device did not stop the run"
fi
grep -q "error: rank 1 of 2: device 'no-such-device' not found" "$dir/log" || fail "no error from rank 1" "$dir/log"

# A rank killed: mpirun ends the others and names it; the checkpoints stay readable.
long="--data $dir/d --f-dim 2 --batch 6 --eval-every 0 --steps 100000"
timeout 120 $mpi "$train" $long --checkpoint-every 5 --out "$dir/k" >"$dir/log" 2>&1 &
runner=$!
n=0
until [ -e "$dir/k/step-00000005.safetensors" ] || [ $n -ge 600 ]; do sleep 0.1; n=$((n + 1)); done
pkill -KILL -f -n "ptn-train $long --checkpoint-every 5 --out $dir/k" || fail "no rank to kill"  # the newest: a rank
status=0
wait $runner || status=$?
[ $status -ne 0 ] && [ $status -ne 124 ] || fail "mpirun ended with $status after a rank was killed" "$dir/log"
grep -q "rank [01] .*exited on signal 9" "$dir/log" || fail "mpirun did not name the killed rank" "$dir/log"
"$check_run" "$dir/k" >/dev/null || fail "a checkpoint is unreadable after the kill"

# SIGTERM to mpirun: the ranks stop at one step, rank 0 writes its checkpoint.
timeout 120 $mpi --mca odls_base_sigkill_timeout 10 "$train" $long --checkpoint-every 100000 --out "$dir/t" \
  >"$dir/log" 2>&1 &
runner=$!
n=0
until grep -q "^{" "$dir/t/log.jsonl" 2>/dev/null || [ $n -ge 600 ]; do sleep 0.1; n=$((n + 1)); done
pkill -TERM -x mpirun || fail "no mpirun to stop"
status=0
wait $runner || status=$?
[ $status -ne 124 ] && [ $status -ne 0 ] || fail "mpirun ended with $status after SIGTERM" "$dir/log"
grep -q "interrupted at step" "$dir/log" || fail "no interruption line" "$dir/log"
[ "$("$check_run" "$dir/t" | wc -l)" -eq 1 ] || fail "not one checkpoint after SIGTERM" "$dir/log"

# ptn-eval sharded over 2 ranks: the same report.
ev="--checkpoint $dir/one/$at4 --data $dir/d --batch 5 --nn-samples 20"
"$eval" $ev --out "$dir/e1" >/dev/null 2>&1 || fail "1-rank eval failed"
$mpi "$eval" $ev --out "$dir/e2" >"$dir/log" 2>&1 || fail "2-rank eval failed" "$dir/log"
for f in eval.json eval.md iou_per_view.csv; do
  sed "s|$dir/e[12]||" "$dir/e1/$f" >"$dir/a"
  sed "s|$dir/e[12]||" "$dir/e2/$f" >"$dir/b"
  cmp -s "$dir/a" "$dir/b" || { diff "$dir/a" "$dir/b"; fail "ptn-eval on 2 ranks differs in $f"; }
done
echo "2 ranks: as 1 rank within 1e-5, bit-identical runs, resume across counts, faults end the run, eval equal"
