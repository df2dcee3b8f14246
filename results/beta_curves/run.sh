#!/usr/bin/env bash
# beta_t over the first 20k frames for each advantage form: halfcheetah/damping/T2 from the
# shipped source, seed 0, the default options otherwise (own source critic, J2 cross-entropy,
# beta not differentiated) and the authors' whole loss (preset=authors_loss); 2k random
# warm-up frames, then 50 updates per 50 frames; one deterministic eval episode of the target
# and the source actor every 1000 frames; beta in metrics.csv is the mean since the last eval.
# A form whose summary exists is skipped.
set -euo pipefail
cd "$(dirname "$0")/../.."
PY=${PY:-.venv/bin/python}
declare -A FORMS=([soft]="loss.advantage=soft" [q]="loss.advantage=q"
                  [authors]="loss.advantage=authors" [authors_loss]="preset=authors_loss")
for form in soft q authors authors_loss; do
  out=results/beta_curves/$form
  [[ -f $out/summary.json ]] && { echo "done: $form"; continue; }
  run=runs/beta_curves/$form
  rm -rf "$run"
  $PY trainers/apt.py task=halfcheetah/damping/T2 ${FORMS[$form]} seed=0 \
    collector.total_frames=20000 collector.init_random_frames=2000 eval.interval=1000 \
    eval.episodes=1 threads=1 tau.mode=off wandb.mode=disabled progress_bar=false \
    hydra.run.dir="$run"
  mkdir -p "$out"
  cp "$run/config.yaml" "$run/metrics.csv" "$run/summary.json" "$out/"
  cp -r "$run/logs/scalars" "$out/scalars" 2>/dev/null || true
done
