# Selection of the choice component's default (docs/design.md section 25), on seeds 1100-1104,
# which only this experiment chooses on (trainers/config/seed_registry.yaml). Candidates:
# `apt_evidence` (EvidenceChoice: fresh training returns choose who acts and the lower bound
# who is deployed) with and without the source floor, against the default it would replace
# (`apt`) and fine-tuning: HalfCheetah reward T1 and damping T1 at 15k frames (apt_heldout's
# settings); Ant legs T1 in choice_selection_ant.
defaults:
  - /algorithms@algorithms: reduced_scale   # trainers/config/algorithms/
  - _self_

name: choice_selection
description: The choice component's candidates on HalfCheetah reward T1 and damping T1 at 15k frames, seeds 1100-1104
frames: 15000
seeds: [1100, 1101, 1102, 1103, 1104]
seeds_role: selection      # they choose the default; never a verdict
overrides: [eval.episodes=5, wandb.mode=disabled, logger=csv, progress_bar=false]
algorithms:
  apt_evidence:
    script: apt
    overrides: [tau.mode=off, collector.init_random_frames=2000, eval.interval=1500,
                choice.rule=evidence]
  apt_evidence_rate_check:  # apt_evidence after its reward T1 cell (design 25): without a
    script: apt             # fresh target episode a source is deployed only while it earns
    overrides: [tau.mode=off, collector.init_random_frames=2000, eval.interval=1500,
                choice.rule=evidence]  # at least the random warm-up's reward per step
  apt_evidence_nofloor:
    script: apt
    overrides: [tau.mode=off, collector.init_random_frames=2000, eval.interval=1500,
                choice.rule=evidence, source_floor=false]
  apt_critic_scale:  # the worth default with J2 in the critic's units (design section 27)
    script: apt
    overrides: [tau.mode=off, collector.init_random_frames=2000, eval.interval=1500,
                loss.j2_scale=critic]
  apt_evidence_critic_scale:  # the evidence rule with J2 in the critic's units (design 27)
    script: apt
    overrides: [tau.mode=off, collector.init_random_frames=2000, eval.interval=1500,
                choice.rule=evidence, loss.j2_scale=critic]
grid:  # in the order the sweep runs them: the default it would replace first
  - tasks: [halfcheetah/reward/T1, halfcheetah/damping/T1]
    algorithms: [apt, zeroshot]
  - tasks: [halfcheetah/reward/T1, halfcheetah/damping/T1]
    algorithms: [apt_critic_scale, apt_evidence_critic_scale]
  - tasks: [halfcheetah/damping/T1]
    algorithms: [apt_evidence_rate_check]
  - tasks: [halfcheetah/reward/T1, halfcheetah/damping/T1]
    algorithms: [finetune]
  - tasks: [halfcheetah/reward/T1]   # damping T1's apt_evidence (commit 9367baa) was stopped;
    algorithms: [apt_evidence]       # at 7f47cca on it runs as apt_evidence_rate_check
  - tasks: [halfcheetah/reward/T1, halfcheetah/damping/T1]
    algorithms: [apt_evidence_nofloor]
  - tasks: [halfcheetah/reward/T1]
    algorithms: [apt_evidence_rate_check]
