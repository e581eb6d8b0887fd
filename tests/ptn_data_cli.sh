#!/bin/sh
# ptn_data_cli.sh PTN_DATA: ptn-data as a user runs it. synth twice with one seed gives
# the same bytes (and another seed other bytes), info and preview read the result, and
# an existing dataset is not replaced without --overwrite.
set -eu
bin=$1
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
run() { "$bin" "$@" >/dev/null 2>&1 || { echo "failed: ptn-data $*"; "$bin" "$@"; exit 1; }; }
small="--count 5 --views 6 --image-size 32 --mask-size 16 --voxels 16 --supersample 2"

run synth --categories chair,airplane $small --seed 7 --threads 1 --out "$dir/a"
run synth --categories chair,airplane $small --seed 7 --threads 2 --out "$dir/b"
run synth --categories chair,airplane $small --seed 8 --out "$dir/c"
for split in train test; do
  cmp "$dir/a/$split.ptnd" "$dir/b/$split.ptnd" || { echo "seed 7 gave different $split bytes"; exit 1; }
  if cmp -s "$dir/a/$split.ptnd" "$dir/c/$split.ptnd"; then echo "seeds 7 and 8 gave the same $split bytes"; exit 1; fi
done
"$bin" info "$dir/a" --verify | grep -q "train.ptnd: 8 objects, 6 views" || { echo "info: wrong summary"; exit 1; }
run preview "$dir/a" --out "$dir/sheet.png" --objects 3 --views 2
[ -s "$dir/sheet.png" ] || { echo "preview wrote no PNG"; exit 1; }

before=$(cksum <"$dir/a/train.ptnd")
if "$bin" synth --categories chair $small --out "$dir/a" 2>"$dir/err"; then echo "replaced a dataset without --overwrite"; exit 1; fi
grep -q "already exists; pass --overwrite" "$dir/err" || { echo "unexpected error: $(cat "$dir/err")"; exit 1; }
[ "$(cksum <"$dir/a/train.ptnd")" = "$before" ] || { echo "the existing dataset was touched"; exit 1; }
run synth --categories chair $small --out "$dir/a" --overwrite --test-share 0
[ ! -e "$dir/a/test.ptnd" ] || { echo "--overwrite left the old test split"; exit 1; }
"$bin" info "$dir/a" | grep -q "train.ptnd: 5 objects" || { echo "overwritten dataset: wrong summary"; exit 1; }
echo "ok"
