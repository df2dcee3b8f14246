#!/usr/bin/env bash
# The whole comparison as a queue of cells: bash queue.sh [WORKERS] starts WORKERS (default 2,
# one per core) processes that each take the next unclaimed cell; a later call adds workers to
# the same queue. Finished seeds are skipped, so the queue can be stopped and started again.
set -euo pipefail
cd "$(dirname "$0")"
workers=${1:-2}
claims=/tmp/aptrl-transfer_10k-claims
pgrep -f run_cell.sh >/dev/null || rm -rf "$claims"  # no worker alive: every claim is stale
mkdir -p "$claims"
mapfile -t cells <<'CELLS'
damping/T2 sac 0 1 2 3 4
damping/T2 apt_authors_loss 0 1 2 3 4
damping/T2 finetune 0 1 2 3 4
damping/T1 sac 0 1 2 3 4
damping/T1 apt 0 1 2 3 4
damping/T1 apt_authors_loss 0 1 2 3 4
damping/T1 apt_shared 0 1 2 3 4
damping/T1 finetune 0 1 2 3 4
damping/T2 apt 0 1 2 3 4
damping/T2 apt_shared 0 1 2 3 4
damping/T2 apt_frozen 0 1 2
damping/T2 apt_delayed3k 0 1 2
damping/T2 apt_source_lr3e-5 0 1 2
CELLS
work() {
  for i in "${!cells[@]}"; do
    mkdir "$claims/$i" 2>/dev/null || continue  # another worker has it
    # shellcheck disable=SC2086
    bash run_cell.sh ${cells[$i]} || echo "failed: ${cells[$i]}"
  done
}
for _ in $(seq "$workers"); do work & done
wait
