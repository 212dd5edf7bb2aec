#!/usr/bin/env bash
# The 36 "real views": partial-view pairs of the real validation fragments (pare sim --from-scan,
# six per cloud, exact ground truth). They share their points, so they are easier than the real
# pairs, and they stay validation data, never training. Their mean IR is the steadiest figure of
# how a model's features do on real geometry; seven real pairs move by one or two between
# neighbouring checkpoints.
# Usage: training/realviews.sh MODEL|fpfh [CSV]
#   makes WORK/realviews (default ../runs/realviews beside the checkout) when it is absent, runs
#   pare eval on it (PARE-Net with MODEL, or FPFH), keeps the per-pair CSV (default
#   WORK/realviews/<model name>.csv) and prints "TR k/36, mean IR x %".
# Environment: PARE (the pare binary; default build/app/pare), WORK, SHARED (default ../shared),
# PARENET_ARGS (extra pare eval options of a PARE-Net run; word-split).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
pare=${PARE:-$here/../build/app/pare}
work=${WORK:-$here/../../runs}
shared=${SHARED:-$here/../../shared}
model=${1:?usage: training/realviews.sh MODEL|fpfh [CSV]}
[[ -x $pare ]] || { echo "realviews.sh: no pare binary at $pare (build first, or set PARE)" >&2; exit 2; }
views=$work/realviews
if [[ ! -f $views/all.txt ]]; then
  kitchen=$shared/data/3dmatch-redkitchen-raw
  demo=$shared/data/3dmatch-demo-geotr
  clouds=("$kitchen/cloud_bin_0.ply" "$kitchen/cloud_bin_1.ply" "$kitchen/cloud_bin_4.ply" "$kitchen/cloud_bin_7.pcd"
          "$demo/src.npy" "$demo/ref.npy")
  for f in "${clouds[@]}"; do
    [[ -f $f ]] || { echo "realviews.sh: $f is missing (the shared data set beside the checkout)" >&2; exit 2; }
  done
  mkdir -p "$views"
  list=$(mktemp)
  for i in 1 2 3 4 5 6; do
    "$pare" sim --from-scan "${clouds[$((i - 1))]}" --pairs 6 --seed "$i" --out "$views/v$i" --quiet > /dev/null
    grep -v '^#' "$views/v$i/pairs.txt" | awk -v d="v$i" '{ $1 = d "/" $1; $2 = d "/" $2; print }' >> "$list"
  done
  mv "$list" "$views/all.txt"
fi
if [[ $model == fpfh ]]; then
  engine=(--engine fpfh)
else
  [[ -f $model ]] || { echo "realviews.sh: no model file $model" >&2; exit 2; }
  read -r -a extra <<< "${PARENET_ARGS:-}"
  engine=(--engine parenet --weights "$model" "${extra[@]}")
fi
csv=${2:-$views/$(basename "${model%.pt}").csv}
"$pare" eval "$views/all.txt" "${engine[@]}" --quiet --csv "$csv" > /dev/null
awk -F, 'NR == 1 { for (i = 1; i <= NF; ++i) col[$i] = i; next }
         { n++; ok += $col["transform_ok"]; ir += $col["ir"] }
         END { if (n == 0) exit 1; printf "TR %d/%d, mean IR %.2f %%\n", ok, n, 100 * ir / n }' "$csv"
