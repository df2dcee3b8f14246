# @package _global_
# apt.py's default before docs/design.md section 20: the source update with the target actor's
# temperature, and the first half of the warm-up acted by the source. Pins the finished
# experiments' cells that ran with it (apt.py's own default since then: each source its own
# temperature, the whole warm-up acted by the source).
loss:
  source_alpha: shared
collector:
  source_frames: null     # half of the warm-up
  source_probe_frames: null # several sources: one equal block each
  random_probe: false     # no random-action probe
