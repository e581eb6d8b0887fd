#!/bin/sh
# ptn_data_cli.sh PTN_DATA FIXTURES: ptn-data as a user runs it. synth twice with one
# seed gives the same bytes (and another seed other bytes), info and preview read the
# result, an existing dataset is not replaced without --overwrite, and a small ShapeNet
# tree and a mesh folder (with one broken mesh, skipped) convert.
set -eu
bin=$1
files=$2
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
run() { "$bin" "$@" >/dev/null 2>&1 || { echo "failed: ptn-data $*"; "$bin" "$@"; exit 1; }; }
small="--views 6 --image-size 32 --mask-size 16 --voxels 16 --supersample 2"

run synth --categories chair,airplane --count 5 $small --seed 7 --threads 1 --out "$dir/a"
run synth --categories chair,airplane --count 5 $small --seed 7 --threads 2 --out "$dir/b"
run synth --categories chair,airplane --count 5 $small --seed 8 --out "$dir/c"
for split in train test; do
  cmp "$dir/a/$split.ptnd" "$dir/b/$split.ptnd" || { echo "seed 7 gave different $split bytes"; exit 1; }
  if cmp -s "$dir/a/$split.ptnd" "$dir/c/$split.ptnd"; then echo "seeds 7 and 8 gave the same $split bytes"; exit 1; fi
done
"$bin" info "$dir/a" --verify | grep -q "train.ptnd: 8 objects, 6 views" || { echo "info: wrong summary"; exit 1; }
run preview "$dir/a" --out "$dir/sheet.png" --objects 3 --views 2
[ -s "$dir/sheet.png" ] || { echo "preview wrote no PNG"; exit 1; }

before=$(cksum <"$dir/a/train.ptnd")
if "$bin" synth --categories chair --count 5 $small --out "$dir/a" 2>"$dir/err"; then echo "replaced a dataset without --overwrite"; exit 1; fi
grep -q "already exists; pass --overwrite" "$dir/err" || { echo "unexpected error: $(cat "$dir/err")"; exit 1; }
[ "$(cksum <"$dir/a/train.ptnd")" = "$before" ] || { echo "the existing dataset was touched"; exit 1; }
run synth --categories chair --count 5 $small --out "$dir/a" --overwrite --test-share 0
[ ! -e "$dir/a/test.ptnd" ] || { echo "--overwrite left the old test split"; exit 1; }
"$bin" info "$dir/a" | grep -q "train.ptnd: 5 objects" || { echo "overwritten dataset: wrong summary"; exit 1; }

# ShapeNetCore v2 and v1 layouts side by side; names from the built-in table.
for m in a b c d e; do mkdir -p "$dir/sn/03001627/$m/models"; cp "$files/mesh_quads.obj" "$dir/sn/03001627/$m/models/model_normalized.obj"; done
mkdir -p "$dir/sn/04379243/t1"; cp "$files/mesh_cube.obj" "$dir/sn/04379243/t1/model.obj"
run shapenet --root "$dir/sn" --categories chair,table --test-share 0 $small --out "$dir/s"
"$bin" info "$dir/s" | grep -q "train.ptnd: 6 objects" || { echo "shapenet: wrong count"; "$bin" info "$dir/s"; exit 1; }
"$bin" info "$dir/s" | grep -q "table *1" || { echo "shapenet: table missing"; exit 1; }

# The paper's sets by name: procedural (wardrobe standing in for cabinet) and ShapeNet.
run synth --categories paper-unseen --count 1 $small --test-share 0 --out "$dir/u"
for c in bed bookshelf wardrobe motorbike train; do
  "$bin" info "$dir/u" | grep -q "$c *1" || { echo "paper-unseen: no $c"; "$bin" info "$dir/u"; exit 1; }
done
for s in 02818832 02871439 02933112 03790512 04468005; do
  mkdir -p "$dir/sn/$s/m1"; cp "$files/mesh_cube.obj" "$dir/sn/$s/m1/model.obj"
done
run shapenet --root "$dir/sn" --categories paper-unseen --test-share 0 $small --out "$dir/su"
for c in bed bookshelf cabinet motorcycle train; do
  "$bin" info "$dir/su" | grep -q "$c *1" || { echo "shapenet paper-unseen: no $c"; "$bin" info "$dir/su"; exit 1; }
done

# A folder of meshes with one that cannot be read: skipped with a warning.
mkdir -p "$dir/m/mugs"
cp "$files/mesh_cube.off" "$files/mesh_negative.obj" "$files/mesh_broken_index.off" "$dir/m/mugs/"
"$bin" meshes --in "$dir/m" $small --test-share 0 --out "$dir/mo" >"$dir/out" 2>"$dir/err" || { echo "meshes failed: $(cat "$dir/err")"; exit 1; }
grep -q "warning: skipped mesh_broken_index" "$dir/err" || { echo "meshes: no warning for the broken mesh: $(cat "$dir/err")"; exit 1; }
"$bin" info "$dir/mo" | grep -q "mugs *2" || { echo "meshes: wrong count"; "$bin" info "$dir/mo"; exit 1; }
echo "ok"
