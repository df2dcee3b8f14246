# A task family the paper does not use, on a robot it does not use: Hopper-v5 with a heavier
# torso (T1, T2), a slippery foot (T3) and lower gravity (T4), built with `ModelParams`.
# Select it with `tasks=hopper_mass`; a family of your own goes in <folder>/tasks/<name>.yaml,
# found with `hydra.searchpath=[file:///abs/path/to/folder] tasks=<name>`.
hopper/mass/source:
  env_id: Hopper-v5
hopper/mass/T1:
  env_id: Hopper-v5
  model_params:
    scale: {body_mass/torso: 1.5}
hopper/mass/T2:
  env_id: Hopper-v5
  model_params:
    scale: {body_mass/torso: 2.0}
hopper/mass/T3:
  env_id: Hopper-v5
  model_params:
    scale: {geom_friction/foot_geom: 0.3}
hopper/mass/T4:
  env_id: Hopper-v5
  model_params:
    set: {opt/gravity: [0.0, 0.0, -6.0]}
