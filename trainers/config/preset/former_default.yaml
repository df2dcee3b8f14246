# @package _global_
# apt.py's default before docs/design.md section 13 (the first slice's `apt` cells): the soft
# advantage of eq:adv, no return guard, the target actor acting and deployed; the source's own
# critic and the first half of the warm-up acted by the source. Pins the finished experiments'
# variants.
loss:
  advantage: soft
  return_guard: false
  source_alpha: shared
collector:
  source_frames: null     # half of the warm-up
  source_probe_frames: null # several sources: one equal block each
  random_probe: false     # no random-action probe
  behaviour: target
deploy: target
init_target: scratch
source_floor: false
