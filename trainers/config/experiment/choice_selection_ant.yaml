# Selection of the choice component's default (docs/design.md section 25), on seeds 1100-1104,
# which only this experiment chooses on (trainers/config/seed_registry.yaml). Candidates:
# `apt_evidence` (EvidenceChoice: fresh training returns choose who acts and the lower bound
# who is deployed) with and without the source floor, against the default it would replace
# (`apt`) and fine-tuning: Ant legs T1 at 25k frames (where apt falls below fine-tuning on
# seeds 200-204 from 20k frames on), evaluations every 2.5k; HalfCheetah in choice_selection.
defaults:
  - /algorithms@algorithms: reduced_scale   # trainers/config/algorithms/
  - _self_

name: choice_selection_ant
description: The choice component's candidates on Ant legs T1 at 25k frames, seeds 1100-1104
frames: 25000
seeds: [1100, 1101, 1102, 1103, 1104]
seeds_role: selection      # they choose the default; never a verdict
overrides: [eval.episodes=5, wandb.mode=disabled, logger=csv, progress_bar=false]
algorithms:
  apt_evidence:
    script: apt
    overrides: [tau.mode=off, collector.init_random_frames=2000, eval.interval=2500,
                choice.rule=evidence]
  apt_evidence_rate_check:  # apt_evidence after the reward T1 cell (design 25): without a
    script: apt             # fresh target episode a source is deployed only while it earns
    overrides: [tau.mode=off, collector.init_random_frames=2000, eval.interval=2500,
                choice.rule=evidence]  # at least the random warm-up's reward per step
  apt_evidence_nofloor:
    script: apt
    overrides: [tau.mode=off, collector.init_random_frames=2000, eval.interval=2500,
                choice.rule=evidence, source_floor=false]
  apt_critic_scale:  # the worth default with J2 in the critic's units (loss.j2_scale=critic,
    script: apt       # TD3+BC's normalisation; design section 27): the target actor, trained
    overrides: [tau.mode=off, collector.init_random_frames=2000, eval.interval=2500,
                loss.j2_scale=critic]  # on the source's frames only, collapses without it
  apt_evidence_critic_scale:  # the evidence rule with J2 in the critic's units (design 27):
    script: apt                # a target actor that keeps learning can then act and be deployed
    overrides: [tau.mode=off, collector.init_random_frames=2000, eval.interval=2500,
                choice.rule=evidence, loss.j2_scale=critic]
  apt:
    script: apt
    overrides: [tau.mode=off, collector.init_random_frames=2000, eval.interval=2500]
  finetune:
    script: finetune
    overrides: [collector.init_random_frames=0, collector.learning_starts=2000,
                eval.interval=2500]
  zeroshot:
    script: zeroshot
    seeds: [0]
    overrides: [eval.interval=2500]
grid:
  - tasks: [ant/legs/T1]
    algorithms: [apt_critic_scale, apt_evidence_critic_scale]
  - tasks: [ant/legs/T1]
    algorithms: [apt_evidence_rate_check]
  - tasks: [ant/legs/T1]
    algorithms: [apt_evidence]
  - tasks: [ant/legs/T1]
    algorithms: [apt_evidence_nofloor]
  - tasks: [ant/legs/T1]
    algorithms: [finetune, apt, zeroshot]
