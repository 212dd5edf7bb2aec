#!/usr/bin/env bash
# Measures the ship criterion of a PARE-Net model file (issue 4) on the real validation pairs
# (real_pairs.txt: the six redkitchen pairs and the demo pair, never trained on; and, when
# ../shared/data/3dmatch-val-voxel is there, its 6 3DMatch and 5 3DLoMatch pairs, each set
# printed on its own line, 3DLoMatch apart; the demo pair is in both, at two resolutions):
#   - PARE-Net registers at least as many pairs (TR) as FPFH + RANSAC in the same run, and
#   - PARE-Net's TR does not drop when every source cloud is turned by a random rotation
#     (pare eval --rotate-source SEED), for each seed of SEEDS.
# Prints one line per run and the verdict; keeps every per-pair CSV in OUT_DIR.
# Usage: training/ship_check.sh MODEL [OUT_DIR]
# Then, for information (not part of the criterion), TR and mean IR of FPFH and the model on the 36
# real partial-view pairs of training/realviews.sh (REALVIEWS=0 skips them).
# Environment: PARE (the pare binary; default build/app/pare), SEEDS (default "1 101 201"),
# REALVIEWS (default 1), PARENET_ARGS (extra pare eval options of every PARE-Net run, e.g.
# "--grid-placements 1"; word-split).
# Exit code: 0 the criterion holds, 1 it does not, 2 a run could not be made.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
pare=${PARE:-$here/../build/app/pare}
seeds=${SEEDS:-1 101 201}
model=${1:?usage: training/ship_check.sh MODEL [OUT_DIR]}
out=${2:-$(mktemp -d)}
[[ -x $pare ]] || { echo "ship_check.sh: no pare binary at $pare (build first, or set PARE)" >&2; exit 2; }
[[ -f $model ]] || { echo "ship_check.sh: no model file $model" >&2; exit 2; }
mkdir -p "$out"

# The sets: NAME FILE. 3dmatch-val-voxel's pairs file is split by its benchmark label.
sets=("real $here/real_pairs.txt")
val=$here/../../shared/data/3dmatch-val-voxel/pairs.txt
if [[ -f $val ]]; then
  for bench in 3DMatch 3DLoMatch; do
    # The split copies live in OUT_DIR, so their paths (relative to the pairs file) are made absolute.
    awk -v b="$bench" -v d="$(dirname "$val")" '!/^#/ && NF > 2 && $3 == b { $1 = d "/" $1; $2 = d "/" $2; print }' \
      "$val" > "$out/val-$bench.txt"
    sets+=("val-$bench $out/val-$bench.txt")
  done
fi

# tr NAME ARGS...: runs pare eval on every set, prints "NAME k/n (set k/n ...)", leaves the
# total k in $registered.
tr_of() {
  local name=$1; shift
  local total=0 count=0 parts="" set file summary frac
  for entry in "${sets[@]}"; do
    read -r set file <<< "$entry"
    summary=$("$pare" eval "$file" --quiet --csv "$out/$name-$set.csv" "$@") ||
      { echo "ship_check.sh: pare eval failed for $name on $set" >&2; exit 2; }
    frac=$(grep -oE 'TR \(RE[^:]*: [0-9]+/[0-9]+' <<< "$summary" | grep -oE '[0-9]+/[0-9]+$') ||
      { echo "ship_check.sh: no TR line in the output for $name on $set" >&2; exit 2; }
    total=$((total + ${frac%/*}))
    count=$((count + ${frac#*/}))
    parts+=" $set $frac"
  done
  registered=$total
  printf '%-22s %s (%s)\n' "$name" "$total/$count" "${parts# }"
}

ok=1
tr_of fpfh --engine fpfh; fpfh=$registered
read -r -a extra <<< "${PARENET_ARGS:-}"
tr_of parenet --engine parenet --weights "$model" "${extra[@]}"; parenet=$registered
(( parenet >= fpfh )) || ok=0
for s in $seeds; do
  tr_of "fpfh-rotated-$s" --engine fpfh --rotate-source "$s"
  tr_of "parenet-rotated-$s" --engine parenet --weights "$model" "${extra[@]}" --rotate-source "$s"
  (( registered >= parenet )) || ok=0
done
# Not part of the criterion, a broader view: the 36 real partial-view pairs (training/realviews.sh),
# where FPFH registers 36. A model that ties FPFH on the seven pairs but loses several of these
# is not yet better on real scans.
if [[ ${REALVIEWS:-1} != 0 ]]; then
  printf '%-22s %s\n' "realviews fpfh" "$(PARE=$pare "$here/realviews.sh" fpfh "$out/realviews-fpfh.csv" 2>&1 | tail -n 1)"
  printf '%-22s %s\n' "realviews parenet" "$(PARE=$pare "$here/realviews.sh" "$model" "$out/realviews-parenet.csv" 2>&1 | tail -n 1)"
fi
echo "per-pair CSVs: $out"
if (( ok )); then
  echo "ship_check.sh: criterion holds (PARE-Net >= FPFH, and rotated >= unrotated for every seed)"
  exit 0
fi
echo "ship_check.sh: criterion not met"
exit 1
