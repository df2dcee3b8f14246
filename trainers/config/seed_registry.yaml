# Every seed set of the experiments (trainers/config/experiment/), its role, and the experiments
# that used it (their experiment-level `seeds`; a zero-shot cell's single seed evaluates a fixed
# policy on fixed episodes and chooses nothing).
#   selection: runs on these seeds chose a default or an option, or found the defect a fix is for;
#   verdict:   runs on these seeds only judged what other seeds chose.
# A verdict experiment never shares a seed with a selection experiment, before or after it
# (tests/test_seed_registry.py). Four sets were judged on first and chosen on later: each is a
# selection set since the first experiment that chose on it, and the verdicts made on it before
# then stand, listed under `verdicts_before` with that note. No other overlap is allowed.
# A set reserved for an experiment not yet run lists it under `reserved_for`.
sets:
  - seeds: [0, 1, 2, 3, 4]
    role: selection
    experiments: [halfcheetah_slice1, slice2, apt_default_candidates, apt_worth_candidates,
                  multi_source, guard_fix]
  - seeds: [0, 1]
    role: selection
    experiments: [smoke]     # the test suite's sweep: it judges the sweep, not a default
  - seeds: [100, 101, 102, 103, 104]
    role: selection
    experiments: [source_floor, floor_critic, source_alpha_damping_t1]
    verdicts_before: [apt_heldout, multi_source_heldout]
    note: >-
      Held out until source_floor chose on them (docs/design.md section 18); the verdicts of
      apt_heldout and multi_source_heldout, made before then, stand.
  - seeds: [200, 201, 202, 203, 204]
    role: verdict
    experiments: [halfcheetah_100k, ant_legs_50k, humanoid_body_50k]
  - seeds: [300, 301, 302, 303, 304]
    role: verdict
    experiments: [multi_source_fresh]
  - seeds: [400, 401, 402, 403, 404]
    role: selection
    experiments: [source_update_diagnosis, source_alpha]
    verdicts_before: [floor_trained_fresh]
    note: >-
      Held out until source_update_diagnosis found the source's collapse on them; the verdict
      of floor_trained_fresh, made before then, stands.
  - seeds: [500, 501, 502, 503, 504]
    role: selection
    experiments: [rate_reference, source_probe]
    verdicts_before: [source_alpha_fresh]
    note: >-
      Held out until rate_reference found its defect on them; the verdict of
      source_alpha_fresh, made before then, stands.
  - seeds: [600, 601, 602, 603, 604]
    role: selection
    experiments: [random_probe]
    verdicts_before: [multi_source_verdict]
    note: >-
      Held out until random_probe found its defect on them; the verdict of
      multi_source_verdict, made before then, stands.
  - seeds: [700, 701, 702, 703, 704]
    role: selection
    experiments: [random_probe_fresh]
  - seeds: [800, 801, 802, 803, 804]
    role: verdict
    experiments: [random_probe_verdict]
  - seeds: [900, 901, 902]
    role: selection
    experiments: [deploy_refresh, behaviour_returns, beta_improvement]
  - seeds: [910, 911, 912, 913, 914]
    role: verdict
    experiments: [behaviour_returns_fresh, behaviour_returns_fresh_halfcheetah]
  - seeds: [920, 921, 922, 923, 924]
    role: verdict
    experiments: [beta_improvement_fresh, beta_improvement_fresh_halfcheetah]
  - seeds: [1000, 1001, 1002, 1003, 1004]
    role: verdict
    experiments: [choice_verdict, choice_verdict_ant]  # declared; no cell has run yet
  - seeds: [1100, 1101, 1102, 1103, 1104]
    role: selection
    experiments: [choice_selection, choice_selection_ant]
