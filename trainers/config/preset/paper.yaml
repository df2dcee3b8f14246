# @package _global_
# The paper's text, read literally (Algorithm alg:apt_rl, eq. eq:adv, eq. eq:update): the
# source actor trained with SAC's actor loss against the target critic (shared critic), the
# soft advantage, J2 = E_mu[-log pi(a_mu|s)], a warm-up of random actions only, the target
# actor acting and deployed. Measured, the shared critic wipes out the source
# (docs/design.md section 1): this preset is the reference, not a recommendation.
loss:
  beta: advantage
  advantage: soft
  j2: cross_entropy
  j2_scale: nats
  beta_reduction: batch
  beta_grad: false
  sync_source: true
  source_critic: shared
  source_alpha: shared    # one temperature, eq:sac_loss's alpha
  return_guard: false
collector:
  source_frames: 0
  source_probe_frames: null # several sources: one equal block each
  random_probe: false     # no random-action probe
choice:
  rule: target            # the target actor acts and is deployed
source_floor: false
