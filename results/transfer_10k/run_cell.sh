#!/usr/bin/env bash
# One cell of the 10k-frame transfer comparison: bash run_cell.sh TASK CELL SEED [SEED ...]
# TASK is a damping or reward target of HalfCheetah (e.g. damping/T2), CELL one of the
# algorithms below. Every learner gets the same 2k frames before its first update (random
# actions; fine-tuning acts with the source), then 50 updates per 50 frames, up to 10k frames;
# deterministic eval of 5 episodes every 1000 frames (APT-RL: of the source actor too). The
# seeds run fused in one process (fast path). Seeds whose summary exists are skipped; each
# finished seed's config, metrics and summary are copied to results/transfer_10k/TASK/CELL/.
set -euo pipefail
cd "$(dirname "$0")/../.."
PY=${PY:-.venv/bin/python}
task=$1 cell=$2
shift 2
declare -A CELLS=(
  [sac]="trainers/sac.py"
  [apt]="trainers/apt.py"
  [apt_authors_loss]="trainers/apt.py preset=authors_loss"
  [apt_shared]="trainers/apt.py loss.source_critic=shared"
  [apt_frozen]="trainers/apt.py loss.sync_source=false"
  [apt_delayed3k]="trainers/apt.py loss.source_critic=shared loss.source_update_start=3000"
  [apt_source_lr3e-5]="trainers/apt.py loss.source_critic=shared optim.source_lr=3e-5"
  [finetune]="trainers/finetune.py collector.init_random_frames=0 collector.learning_starts=2000"
)
out=results/transfer_10k/$task/$cell
todo=()
for s in "$@"; do [[ -f $out/seed$s/summary.json ]] || todo+=("$s"); done
if ((${#todo[@]} == 0)); then echo "done: $task $cell"; exit 0; fi
seeds=$(IFS=,; echo "${todo[*]}")
run=runs/transfer_10k/$task/$cell/seeds${seeds//,/-}
rm -rf "$run"
# shellcheck disable=SC2086
$PY ${CELLS[$cell]} task=halfcheetah/$task "seeds=[$seeds]" collector.total_frames=10000 \
  eval.interval=1000 eval.episodes=5 threads=1 wandb.mode=disabled progress_bar=false \
  $([[ $cell == sac || $cell == finetune ]] || echo tau.mode=off) \
  $([[ $cell == finetune ]] || echo collector.init_random_frames=2000) \
  hydra.run.dir="$run"
for s in "${todo[@]}"; do
  dir=$run; ((${#todo[@]} > 1)) && dir=$run/seed$s
  mkdir -p "$out/seed$s"
  cp "$dir/config.yaml" "$dir/metrics.csv" "$dir/summary.json" "$out/seed$s/"
done
