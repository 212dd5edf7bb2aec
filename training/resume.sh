#!/usr/bin/env bash
# Goes on with the PARE-Net training run on any machine, fresh or not:
#   1. makes the simulated data when it is absent (training scenes 0..SCENES-1, two processes;
#      monitor scenes 500-502, which training never sees);
#   2. resumes RUN when it holds a checkpoint, else starts it from training/parenet-3dmatch-5cm-wip.pt
#      (random weights when that file is absent).
# Usage: training/resume.sh [extra pare train options]   (runs in the foreground; use nohup)
# Environment: PARE (the pare binary; default build/app/pare), WORK (where data and the run go;
# default ../runs beside the checkout), RUN (default run), SCENES (default 200, at most 500),
# ITERATIONS (default 100000).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
pare=${PARE:-$here/../build/app/pare}
work=${WORK:-$here/../../runs}
run=${RUN:-run}
scenes=${SCENES:-200}
iterations=${ITERATIONS:-100000}
[[ -x $pare ]] || { echo "resume.sh: no pare binary at $pare (build first, or set PARE)" >&2; exit 2; }
((scenes >= 2 && scenes <= 500)) || { echo "resume.sh: SCENES must be 2..500 (500+ are held out)" >&2; exit 2; }
mkdir -p "$work"
cd "$work"

# Two halves in parallel, one core each (pare sim is deterministic: the same scenes every time).
half=$((scenes / 2))
make_scenes() {  # first count dir
  [[ -f $3/pairs.txt ]] && return 0
  rm -rf "$3"
  OMP_NUM_THREADS=1 "$pare" sim --scenes "$2" --first-scene "$1" --out "$3" --quiet > "$3.log" 2>&1 ||
    { echo "resume.sh: pare sim for $3 failed, see $work/$3.log" >&2; return 1; }
}
make_scenes 0 "$half" sim-a-$scenes & a=$!
make_scenes "$half" $((scenes - half)) sim-b-$scenes & b=$!
make_scenes 500 3 simheld & c=$!
wait $a
wait $b
wait $c

# The monitor: 24 unseen pairs with overlap > 0.3 (every third), evaluated with the validation.
if [[ ! -f simheld/sub.txt ]]; then
  awk '!/^#/ && NF > 4 && $4 > 0.3 { if (n++ % 3 == 0 && k++ < 24) print }' simheld/pairs.txt > simheld/sub.txt
fi

init=()
if [[ ! -f $run/checkpoint.state && -f $here/parenet-3dmatch-5cm-wip.pt ]]; then
  init=(--init "$here/parenet-3dmatch-5cm-wip.pt")
fi
exec nice -n 3 "$pare" train --config 3dmatch-5cm --data sim-a-$scenes sim-b-$scenes "${init[@]}" --out "$run" \
  --lr 5e-4 --backbone-coarse 1 --accumulate 4 --epoch 3800 --ema 0.995 --iterations "$iterations" \
  --validate "$here/real_pairs.txt" --monitor simheld/sub.txt --validate-every 100 --checkpoint-every 10 \
  --threads 2 "$@"
