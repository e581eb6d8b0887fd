#!/usr/bin/env bash
# bad_input.sh PTN_DATA PTN_TRAIN PTN_EVAL PTN_PREDICT: every program, fed bad input (missing,
# empty, truncated, wrong magic or version, wrong shapes, NaN, a directory or FIFO for a file,
# an unwritable output), prints one "error: ..." line naming the cause, exits with a status
# from 1 to 127 (128 and up is a signal: a crash) and leaves the existing outputs as they were.
# Prints one line per case; the table in docs/reliability.md is this output.
set -euo pipefail
data=$1 train=$2 eval=$3 predict=$4
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
in=$dir/in out=$dir/out
mkdir -p "$in" "$out"

# --- Good inputs, and existing outputs the bad runs must leave alone ---------------------
synth() { "$data" synth --count 4 --views 4 --test-share 0.25 --threads 1 "$@" >/dev/null; }
synth --out "$out/dataset"                      # an existing ptn-data output, also the good input
synth --image-size 32 --out "$in/image32"
synth --voxels 16 --out "$in/voxels16"
good=$out/dataset
tiny=(--f-dim 2 --batch 2 --views 0,1 --steps 1)
"$train" --data "$good" "${tiny[@]}" --out "$out/run" >/dev/null 2>&1
ckpt=$out/run/step-00000001.safetensors
"$eval" --checkpoint "$ckpt" --data "$good" --limit 1 --nn-samples 2 --out "$out/eval" >/dev/null 2>&1
"$predict" --checkpoint "$ckpt" --data "$good" --out "$out/pred" >/dev/null 2>&1
[ -s "$out/eval/eval.json" ] && [ -s "$out/pred.npy" ] || { echo "the good runs wrote no output"; exit 1; }

# Every entry under out/, and each file's size, mtime and checksum: any write shows (a
# directory's own mtime may change: a temporary file made and removed there is no output).
snapshot() { (cd "$out" && find . -printf '%p %y\n' | sort && find . -type f -printf '%p %s %T@ ' -exec cksum {} \; | sort); }
before=$(snapshot)

# --- Bad inputs --------------------------------------------------------------------------
# overwrite FILE OFFSET BYTES: overwrites bytes in place (BYTES as printf escapes).
overwrite() { printf "$3" | dd of="$1" bs=1 seek="$2" conv=notrunc status=none; }
# offset FILE TEXT: byte offset of the first TEXT in FILE.
offset() { grep -abo -F -- "$2" "$1" | head -1 | cut -d: -f1; }
# split_with DIR FILE: a dataset directory DIR whose train.ptnd is FILE (test.ptnd stays good).
split_with() { mkdir -p "$1" && cp "$2" "$1/train.ptnd" && cp "$good/test.ptnd" "$1/test.ptnd"; }
# run_with DIR CHECKPOINT: a run directory holding only CHECKPOINT as step 1.
run_with() { mkdir -p "$1" && cp "$2" "$1/step-00000001.safetensors"; }

bytes=$(stat -c %s "$good/train.ptnd")
mkdir -p "$in/empty" "$in/dir-split/train.ptnd" "$in/no-test"
: >"$in/empty.ptnd"; split_with "$in/empty" "$in/empty.ptnd"
head -c $((bytes / 2)) "$good/train.ptnd" >"$in/short.ptnd"; split_with "$in/short" "$in/short.ptnd"
cp "$good/train.ptnd" "$in/magic.ptnd"; overwrite "$in/magic.ptnd" 0 'XTND'; split_with "$in/magic" "$in/magic.ptnd"
cp "$good/train.ptnd" "$in/version.ptnd"; overwrite "$in/version.ptnd" 8 '\x02'; split_with "$in/version" "$in/version.ptnd"
cp "$good/train.ptnd" "$in/record.ptnd"; overwrite "$in/record.ptnd" $((bytes / 2)) '\x55\xaa'
cp "$good/test.ptnd" "$in/dir-split/test.ptnd"
cp "$good/train.ptnd" "$in/no-test/train.ptnd"
split_with "$in/val32" "$good/train.ptnd"; cp "$in/image32/train.ptnd" "$in/val32/val.ptnd"
mkfifo "$in/fifo"

# Meshes: empty, truncated (a face past the vertices), NaN coordinates, not a mesh at all.
mkdir -p "$in/meshes"/{empty,short,nan,binary}
: >"$in/meshes/empty/a.obj"
printf 'v 0 0 0\nv 1 0 0\nf 1 2 3\n' >"$in/meshes/short/a.obj"
printf 'v 0 0 0\nv 1 0 0\nv nan 1 0\nf 1 2 3\n' >"$in/meshes/nan/a.obj"
head -c 300 "$good/train.ptnd" >"$in/meshes/binary/a.off"

# Checkpoints: empty, truncated, not safetensors, a newer format, another f_dim, NaN weights.
: >"$in/empty.safetensors"
head -c 1000 "$ckpt" >"$in/short.safetensors"
cp "$good/train.ptnd" "$in/magic.safetensors"
cp "$ckpt" "$in/version.safetensors"; overwrite "$in/version.safetensors" "$(offset "$ckpt" 'ptn-checkpoint 1')" 'ptn-checkpoint 2'
cp "$ckpt" "$in/fdim.safetensors"; overwrite "$in/fdim.safetensors" "$(offset "$ckpt" '"ptn.f_dim":"2"')" '"ptn.f_dim":"4"'
# For a resume the width comes from the stored options: another f_dim there too.
overwrite "$in/fdim.safetensors" "$(offset "$ckpt" '\"f_dim\":2')" '\\"f_dim\\":4'
header=$(od -An -t u8 -N 8 "$ckpt" | tr -d ' ')
entry=$(grep -ao '"encoder.conv1.weight":{[^}]*}' "$ckpt")
first=$(sed -E 's/.*"data_offsets":\[([0-9]+),.*/\1/' <<<"$entry")
cp "$ckpt" "$in/nan.safetensors"; overwrite "$in/nan.safetensors" $((8 + header + first + 4 * 5)) '\x00\x00\xc0\x7f'
for c in empty short magic version fdim nan; do run_with "$in/run-$c" "$in/$c.safetensors"; done
# The dataset the run was trained on, moved away: the stored path, edited to the same length.
run_with "$in/run-nodata" "$ckpt"
overwrite "$in/run-nodata/step-00000001.safetensors" "$(offset "$ckpt" "$good")" "${good%?}X"

# Config files: NaN, a typo'd option, not a file, not readable as a config.
printf 'lr = nan\n' >"$in/nan.toml"
printf 'learning-rate = 1e-3\n' >"$in/typo.toml"
printf 'lr = [\n' >"$in/broken.toml"

# Images: empty, truncated, text, a directory.
: >"$in/empty.png"
head -c 60 "$out/pred.png" >"$in/short.png"
printf 'not an image\n' >"$in/text.png"
mkdir -p "$in/dir.png"

# Unwritable outputs: a path below a regular file, and an existing directory that even root
# cannot write (sysfs refuses new files).
notdir=$in/magic.ptnd/sub
ro=/sys

# --- The cases -----------------------------------------------------------------------------
failures=0 cases=0
# expect NAME REGEX COMMAND...: the command fails with status 1..127 and exactly one stderr
# line, "error: ..." matching REGEX, and out/ is unchanged.
expect() {
  local name=$1 regex=$2 status=0 problem=
  shift 2
  rm -rf "$dir/new"  # a fresh place for outputs a case may create
  timeout -k 5 60 "$@" </dev/null >"$dir/stdout" 2>"$dir/stderr" || status=$?
  local msg lines after
  msg=$(head -c 400 "$dir/stderr")
  lines=$(wc -l <"$dir/stderr")
  after=$(snapshot)
  if [ "$status" -eq 0 ]; then problem="succeeded"
  elif [ "$status" -eq 124 ]; then problem="hung (killed after 60 s)"
  elif [ "$status" -ge 128 ]; then problem="crashed (status $status)"
  elif [ "$lines" -ne 1 ]; then problem="$lines lines on stderr"
  elif ! grep -Eq -- "^error: .*($regex)" "$dir/stderr"; then problem="message does not match /$regex/"
  fi
  [ "$after" = "$before" ] || problem="${problem:+$problem, }touched the existing outputs"
  cases=$((cases + 1))
  if [ -n "$problem" ]; then
    failures=$((failures + 1))
    printf 'FAIL %-26s %s: %s\n' "$name" "$problem" "$msg"
    diff <(echo "$before") <(echo "$after") | head -5 || true
    before=$after
  else
    printf 'ok   %-26s %s\n' "$name" "$msg"
  fi
}

D=("$data")
expect data-info-missing        "no such dataset"            "${D[@]}" info "$in/nonexistent"
expect data-info-empty          "empty file"                 "${D[@]}" info "$in/empty.ptnd"
expect data-info-truncated      "truncated"                  "${D[@]}" info "$in/short.ptnd"
expect data-info-magic          "bad magic"                  "${D[@]}" info "$in/magic.ptnd"
expect data-info-version        "version 2"                  "${D[@]}" info "$in/version.ptnd"
expect data-info-directory      "is a directory"             "${D[@]}" info "$in/dir-split"
expect data-info-fifo           "not a regular file"         "${D[@]}" info "$in/fifo"
expect data-verify-record       "record 1.*checksum"         "${D[@]}" info --verify "$in/record.ptnd"
expect data-meshes-missing      "nonexistent"                "${D[@]}" meshes --in "$in/nonexistent" --out "$out/dataset"
expect data-meshes-empty        "empty"                      "${D[@]}" meshes --in "$in/meshes/empty" --out "$out/dataset" --overwrite
expect data-meshes-truncated    "vertex|index"               "${D[@]}" meshes --in "$in/meshes/short" --out "$out/dataset" --overwrite
expect data-meshes-nan          "nan|finite"                 "${D[@]}" meshes --in "$in/meshes/nan" --out "$out/dataset" --overwrite
expect data-meshes-binary       "NUL bytes"                  "${D[@]}" meshes --in "$in/meshes/binary" --out "$out/dataset" --overwrite
expect data-synth-exists        "already exists"             "${D[@]}" synth --count 1 --out "$out/dataset"
expect data-synth-notdir        "not a directory|Not a directory" "${D[@]}" synth --count 1 --out "$notdir"
expect data-synth-readonly      "$ro.*(denied|Read-only)"    "${D[@]}" synth --count 1 --out "$ro"
expect data-preview-readonly    "$ro/sheet.png"              "${D[@]}" preview "$good" --out "$ro/sheet.png"

T=("$train")
expect train-data-missing       "nonexistent/train.ptnd"     "${T[@]}" --data "$in/nonexistent" "${tiny[@]}" --out "$dir/new/run"
expect train-data-empty         "empty file"                 "${T[@]}" --data "$in/empty" "${tiny[@]}" --out "$dir/new/run"
expect train-data-truncated     "truncated"                  "${T[@]}" --data "$in/short" "${tiny[@]}" --out "$dir/new/run"
expect train-data-magic         "bad magic"                  "${T[@]}" --data "$in/magic" "${tiny[@]}" --out "$dir/new/run"
expect train-data-version       "version 2"                  "${T[@]}" --data "$in/version" "${tiny[@]}" --out "$dir/new/run"
expect train-data-directory     "is a directory"             "${T[@]}" --data "$in/dir-split" "${tiny[@]}" --out "$dir/new/run"
expect train-image-size         "image"                      "${T[@]}" --data "$in/image32" "${tiny[@]}" --out "$dir/new/run"
expect train-voxels             "voxel"                      "${T[@]}" --data "$in/voxels16" "${tiny[@]}" --out "$dir/new/run"
expect train-val-image-size     "val.ptnd.*image"            "${T[@]}" --data "$in/val32" "${tiny[@]}" --out "$dir/new/run"
expect train-lr-nan             "--lr"                       "${T[@]}" --data "$good" "${tiny[@]}" --lr nan --out "$dir/new/run"
expect train-lambda-nan         "--lambda-proj"              "${T[@]}" --data "$good" "${tiny[@]}" --lambda-proj nan --out "$dir/new/run"
expect train-minutes-nan        "--minutes"                  "${T[@]}" --data "$good" "${tiny[@]}" --minutes nan --out "$dir/new/run"
expect train-checkpoint-every-0 "--checkpoint-every"         "${T[@]}" --data "$good" "${tiny[@]}" --checkpoint-every 0 --out "$dir/new/run"
expect train-log-every-0        "--log-every"                "${T[@]}" --data "$good" "${tiny[@]}" --log-every 0 --out "$dir/new/run"
expect train-config-missing     "nonexistent.toml"           "${T[@]}" --config-file "$in/nonexistent.toml" --data "$good" --out "$dir/new/run"
expect train-config-nan         "--lr"                       "${T[@]}" --config-file "$in/nan.toml" --data "$good" "${tiny[@]}" --out "$dir/new/run"
expect train-config-typo        "learning-rate"              "${T[@]}" --config-file "$in/typo.toml" --data "$good" --out "$dir/new/run"
expect train-config-broken      "nonexistent|broken.toml|lr" "${T[@]}" --config-file "$in/broken.toml" --data "$good" --out "$dir/new/run"
expect train-config-directory   "$in"                        "${T[@]}" --config-file "$in" --data "$good" --out "$dir/new/run"
expect train-out-exists         "already holds checkpoints"  "${T[@]}" --data "$good" "${tiny[@]}" --out "$out/run"
expect train-out-notdir         "magic.ptnd"                 "${T[@]}" --data "$good" "${tiny[@]}" --out "$notdir"
expect train-out-readonly       "$ro.*(denied|Read-only|cannot)" "${T[@]}" --data "$good" "${tiny[@]}" --out "$ro"
expect train-resume-missing     "no readable checkpoint"     "${T[@]}" --resume "$in/nonexistent"
expect train-resume-empty       "no readable checkpoint.*too short" "${T[@]}" --resume "$in/run-empty"
expect train-resume-truncated   "no readable checkpoint.*truncated" "${T[@]}" --resume "$in/run-short"
expect train-resume-magic       "no readable checkpoint.*not a safetensors" "${T[@]}" --resume "$in/run-magic"
expect train-resume-version     "ptn-checkpoint 2"           "${T[@]}" --resume "$in/run-version"
expect train-resume-f-dim       "shape"                      "${T[@]}" --resume "$in/run-fdim"
expect train-resume-nan         "NaN|finite"                 "${T[@]}" --resume "$in/run-nan"
expect train-resume-no-data     "dataseX/train.ptnd"          "${T[@]}" --resume "$in/run-nodata"
expect train-resume-file        "not a directory"            "${T[@]}" --resume "$ckpt"

E=("$eval" --limit 1 --nn-samples 2 --out "$out/eval")
expect eval-checkpoint-missing  "no such checkpoint"         "${E[@]}" --checkpoint "$in/nonexistent" --data "$good"
expect eval-checkpoint-empty    "too short"                  "${E[@]}" --checkpoint "$in/empty.safetensors" --data "$good"
expect eval-checkpoint-truncated "truncated"                 "${E[@]}" --checkpoint "$in/short.safetensors" --data "$good"
expect eval-checkpoint-magic    "not a safetensors"          "${E[@]}" --checkpoint "$in/magic.safetensors" --data "$good"
expect eval-checkpoint-version  "ptn-checkpoint 2"           "${E[@]}" --checkpoint "$in/version.safetensors" --data "$good"
expect eval-checkpoint-f-dim    "shape"                      "${E[@]}" --checkpoint "$in/fdim.safetensors" --data "$good"
expect eval-checkpoint-nan      "NaN|finite"                 "${E[@]}" --checkpoint "$in/nan.safetensors" --data "$good"
expect eval-checkpoint-directory "is a directory"            "${E[@]}" --checkpoint "$in" --data "$good"
expect eval-checkpoint-fifo     "not a regular file"         "${E[@]}" --checkpoint "$in/fifo" --data "$good"
expect eval-data-missing        "no such dataset"            "${E[@]}" --checkpoint "$ckpt" --data "$in/nonexistent"
expect eval-split-missing       "test.ptnd: no such split"   "${E[@]}" --checkpoint "$ckpt" --data "$in/no-test"
expect eval-data-truncated      "truncated"                  "${E[@]}" --checkpoint "$ckpt" --data "$in/short" --split train
expect eval-image-size          "image"                      "${E[@]}" --checkpoint "$ckpt" --data "$in/image32"
expect eval-voxels              "voxel"                      "${E[@]}" --checkpoint "$ckpt" --data "$in/voxels16"
expect eval-out-notdir          "magic.ptnd"                 "$eval" --checkpoint "$ckpt" --data "$good" --limit 1 --nn-samples 2 --out "$notdir"
expect eval-out-readonly        "$ro"                        "$eval" --checkpoint "$ckpt" --data "$good" --limit 1 --nn-samples 2 --out "$ro"

P=("$predict" --out "$out/pred")
expect predict-image-missing    "no such file"               "${P[@]}" --checkpoint "$ckpt" --image "$in/nonexistent.png"
expect predict-image-empty      "empty"                      "${P[@]}" --checkpoint "$ckpt" --image "$in/empty.png"
expect predict-image-truncated  "short.png"                  "${P[@]}" --checkpoint "$ckpt" --image "$in/short.png"
expect predict-image-text       "text.png"                   "${P[@]}" --checkpoint "$ckpt" --image "$in/text.png"
expect predict-image-directory  "is a directory"             "${P[@]}" --checkpoint "$ckpt" --image "$in/dir.png"
expect predict-image-fifo       "fifo"                       "${P[@]}" --checkpoint "$ckpt" --image "$in/fifo"
expect predict-checkpoint-truncated "truncated"              "${P[@]}" --checkpoint "$in/short.safetensors" --data "$good"
expect predict-checkpoint-f-dim "shape"                      "${P[@]}" --checkpoint "$in/fdim.safetensors" --data "$good"
expect predict-checkpoint-nan   "NaN|finite"                 "${P[@]}" --checkpoint "$in/nan.safetensors" --data "$good"
expect predict-data-version     "version 2"                  "${P[@]}" --checkpoint "$ckpt" --data "$in/version" --split train
expect predict-image-size       "image"                      "${P[@]}" --checkpoint "$ckpt" --data "$in/image32"
expect predict-object-range     "--object 9 out of range"    "${P[@]}" --checkpoint "$ckpt" --data "$good" --object 9
expect predict-out-notdir       "magic.ptnd"                 "$predict" --checkpoint "$ckpt" --data "$good" --out "$notdir/p"
expect predict-out-readonly     "$ro: cannot write"                "$predict" --checkpoint "$ckpt" --data "$good" --out "$ro/p"
# One output a directory: the others, written before it, must not be replaced either.
for f in npy binvox png; do cp -p "$out/pred.$f" "$out/half.$f"; done
mkdir -p "$out/half.obj" "$out/half-eval/eval.json"
cp -p "$out/eval/iou_per_view.csv" "$out/eval/iou_per_view.png" "$out/half-eval/"
before=$(snapshot)
expect predict-out-directory    "half.obj.*not a regular file" "$predict" --checkpoint "$ckpt" --data "$good" --out "$out/half"
expect eval-out-directory       "eval.json.*not a regular file" "$eval" --checkpoint "$ckpt" --data "$good" --limit 1 --nn-samples 2 --out "$out/half-eval"

echo "$cases cases, $failures failed"
[ "$failures" -eq 0 ]
