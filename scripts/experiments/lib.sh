# Sourced by the experiment scripts: the size presets, and steps that skip what is done,
# so that re-running a script after an interruption continues where it stopped.
# Usage inside a script: exp_init NAME SIZE; then exp_data, exp_train, exp_eval.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/../.."
bin=${PTN_BIN:-build/trainer}  # the programs (the tests point it at their build)

# exp_init NAME SIZE: the sizes, and $dir (experiments/SIZE/NAME, under PTN_EXP_DIR if set).
#   tiny:  a few steps on a few objects, to test the scripts (ctest experiments_tiny)
#   small: what docs/results.md reports, on two CPU cores with lavapipe
#   paper: the paper's scale for a GPU (f_dim 64, its recipe, about 100 epochs), with
#          the encoder pre-trained and frozen as in the paper
exp_init() {
  name=$1 size=${2:-small}
  case $size in
    tiny) config=small objects=5 steps=4 eval_every=2 eval_objects=2 train_eval=2 figure=2 nn=50
      train=(--f-dim 4 --batch 2 --checkpoint-every 2 --log-every 1)
      pretrain=(--f-dim 4 --curriculum 1,2 --batches 2,2 --steps 2) ;;
    small) config=small objects=400 steps=2000 eval_every=500 eval_objects=40 train_eval=80 figure=4 nn=2000
      train=(--checkpoint-every 500)
      pretrain=() ;;  # the encoder trained jointly: as good as a pre-trained one here (docs/training.md)
    paper) config=paper objects=2000 steps=80000 eval_every=5000 eval_objects=200 train_eval=400 figure=4 nn=20000
      train=(--checkpoint-every 5000)
      pretrain=(--f-dim 64 --preset paper --steps 10000) ;;  # steps per stage: our choice, the paper gives none
    *) echo "$0: size must be tiny, small or paper, not '$size'" >&2; exit 2 ;;
  esac
  root=${PTN_EXP_DIR:-experiments}/$size
  dir=$root/$name
  mkdir -p "$dir"
  [ -x "$bin/ptn-train" ] || scripts/setup.sh
}

# exp_data OUT SYNTH_CATEGORIES SHAPENET_CATEGORIES COUNT [ptn-data options]: a dataset,
# procedural unless PTN_SHAPENET names a ShapeNetCore root. Written beside and renamed,
# so an interrupted conversion is redone rather than used.
exp_data() {
  local out=$1 synth=$2 shapenet=$3 count=$4
  shift 4
  [ -e "$out/done" ] && return
  rm -rf "$out.partial"
  if [ -n "${PTN_SHAPENET:-}" ]; then
    "$bin/ptn-data" shapenet --root "$PTN_SHAPENET" --categories "$shapenet" --out "$out.partial" "$@"
  else
    "$bin/ptn-data" synth --categories "$synth" --count "$count" --seed 1 --out "$out.partial" "$@"
  fi
  touch "$out.partial/done"
  rm -rf "$out"
  mv "$out.partial" "$out"
}

# exp_checkpoint RUN STEPS: the path of RUN's checkpoint at STEPS.
exp_checkpoint() { printf '%s/step-%08d.safetensors' "$1" "$2"; }

# exp_train RUN STEPS [ptn-train options]: trains to STEPS, resuming RUN's newest
# checkpoint when there is one.
exp_train() {
  local run=$1 total=$2
  shift 2
  if [ -e "$(exp_checkpoint "$run" "$total")" ]; then
    echo "== $run: trained ($total steps)"
  elif ls "$run"/step-*.safetensors >/dev/null 2>&1; then
    echo "== $run: resuming to $total steps"
    "$bin/ptn-train" --resume "$run" --steps "$total"
  else
    echo "== $run: training $total steps"
    rm -rf "$run"  # an earlier start that died before its first checkpoint
    "$bin/ptn-train" --out "$run" --steps "$total" --config "$config" --eval-every "$eval_every" \
      --eval-objects "$eval_objects" "${train[@]}" "$@"
  fi
}

# exp_encoder RUN VIEWS DATA: the ptn-train options that take the encoder from a
# pre-training of RUN on DATA's VIEWS (the curriculum run or resumed to its end), or none
# where the size trains the encoder jointly.
exp_encoder() {
  local run=$1 views=$2 data=$3
  encoder=()
  [ ${#pretrain[@]} -eq 0 ] && return
  if [ ! -e "$run/done" ]; then
    if ls "$run"/step-*.safetensors >/dev/null 2>&1; then
      echo "== $run: resuming the pre-training"
      "$bin/ptn-pretrain" --resume "$run"
    else
      echo "== $run: pre-training the encoder"
      rm -rf "$run"
      "$bin/ptn-pretrain" --data "$data" --views "$views" --out "$run" "${pretrain[@]}"
    fi
    touch "$run/done"
  fi
  encoder=(--encoder "$(ls "$run"/step-*.safetensors | sort | tail -n 1)" --freeze-encoder)
}

# exp_losses DIR DATA VIEWS [ptn-train options]: PTN-Proj, PTN-Comb and CNN-Vol trained on
# DATA's VIEWS (all, narrow, sparse) into DIR/proj, DIR/comb and DIR/vol, then evaluated side
# by side, from all views, on DATA's test split (with the figure) into DIR/test and on
# $train_eval training objects into DIR/train; the nearest neighbours search the training
# objects from VIEWS only, as the models saw them.
exp_losses() {
  local dir=$1 data=$2 views=$3 loss
  shift 3
  local checkpoints=()
  for loss in proj comb vol; do
    exp_train "$dir/$loss" "$steps" --data "$data" --loss "$loss" --views "$views" "$@"
    checkpoints+=(--checkpoint "$(exp_checkpoint "$dir/$loss" "$steps")" --name "$loss")
  done
  local common=("${checkpoints[@]}" --data "$data" --nn-views "$views")
  exp_eval "$dir/test" "${common[@]}" --split test --figure "$figure"
  exp_eval "$dir/train" "${common[@]}" --split train --limit "$train_eval"
}

# exp_eval OUT [ptn-eval options]: one ptn-eval run, skipped when OUT holds its eval.json.
exp_eval() {
  local out=$1
  shift
  [ -e "$out/eval.json" ] && return
  rm -rf "$out.partial"
  "$bin/ptn-eval" --out "$out.partial" --nn-samples "$nn" "$@"
  rm -rf "$out"
  mv "$out.partial" "$out"
}

# exp_elapsed START: minutes since START (seconds since the epoch), for the summary.
exp_elapsed() { echo "$(( ($(date +%s) - $1 + 30) / 60 )) min"; }
