"""`ModelParams` on any MuJoCo field, tasks registered from Python or YAML, plain gym ids."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest
from helpers import untrained_checkpoint
from test_scripts import read_metrics, run_script

from aptrl_torchrl import list_tasks, make_env, tasks
from aptrl_torchrl.tasks import load_task_file, register_task
from aptrl_torchrl.transforms import ModelParams


@pytest.fixture(autouse=True)
def restore_the_registry(monkeypatch):
    """Each test's registrations are undone afterwards."""
    monkeypatch.setattr(tasks, "TASKS", dict(tasks.TASKS))


def model_of(env):
    env.reset()
    return env.base_env._env.unwrapped.model


def test_model_params_set_and_scale_named_elements():
    base = model_of(make_env("Hopper-v5"))
    edit = ModelParams(
        set={"opt/gravity": [0.0, 0.0, -5.0], "dof_damping/foot_joint": 2.5},
        scale={
            "body_mass/torso": 2.0,
            "geom_friction/foot_geom": 0.5,
            "actuator_gear/#0": 3,
        },
    )
    register_task("test/hopper/edited", "Hopper-v5", [edit], overwrite=True)
    model = model_of(make_env("test/hopper/edited"))
    torso, foot = 1, 4  # body and geom ids
    assert model.body_mass[torso] == pytest.approx(2 * base.body_mass[torso])
    assert model.body_mass[2] == base.body_mass[2]  # others untouched
    np.testing.assert_allclose(model.geom_friction[foot], 0.5 * base.geom_friction[foot])
    np.testing.assert_allclose(model.opt.gravity, [0, 0, -5])
    assert model.actuator_gear[0, 0] == pytest.approx(3 * base.actuator_gear[0, 0])
    assert model.dof_damping[model.jnt_dofadr[5]] == 2.5  # foot_joint is joint 5
    assert model.body_subtreemass[0] > base.body_subtreemass[0]  # derived constants follow


def test_unknown_names_fail_when_the_env_is_built():
    register_task(
        "test/hopper/bad", "Hopper-v5", [ModelParams(scale={"body_mass/torsoo": 2})], overwrite=True
    )
    with pytest.raises(ValueError, match=r"Unknown body 'torsoo'.*'thigh'"):
        make_env("test/hopper/bad")
    register_task(
        "test/hopper/bad", "Hopper-v5", [ModelParams(set={"body_masss/torso": 1})], overwrite=True
    )
    with pytest.raises(ValueError, match="Unknown model field 'body_masss'.*body_mass"):
        make_env("test/hopper/bad")
    with pytest.raises(ValueError, match="finite"):
        ModelParams(set={"body_mass/torso": float("nan")})
    with pytest.raises(ValueError, match="<field>/<name>"):
        ModelParams(set={"body_mass": 1.0})


def test_registry_refuses_clashes_and_accepts_gym_ids():
    with pytest.raises(ValueError, match="exists already"):
        register_task("halfcheetah/damping/T1", "HalfCheetah-v5")
    with pytest.raises(ValueError, match="gymnasium env id"):
        register_task("test/nothing", "NoSuchEnv-v0")
    assert make_env("Walker2d-v5").reset()["observation"].shape == (17,)
    with pytest.raises(ValueError, match="register_task"):
        make_env("walker/unknown/T1")


def test_each_env_gets_its_own_transform():
    register_task(
        "test/hopper/twice",
        "Hopper-v5",
        [ModelParams(scale={"body_mass/torso": 2})],
        overwrite=True,
    )
    a, b = make_env("test/hopper/twice"), make_env("test/hopper/twice")
    assert a.transform[0] is not b.transform[0]
    assert model_of(a).body_mass[1] == pytest.approx(model_of(b).body_mass[1])


# the family of the tutorial docs/tutorials/new_robot.md, so that its YAML runs here
TUTORIAL = Path(__file__).resolve().parents[1] / "docs" / "tutorials" / "new_robot.md"
FAMILY = re.search(r"```yaml\n(.*?)```", TUTORIAL.read_text(), re.S).group(1)


def test_a_yaml_family_from_a_user_folder_trains_with_apt(tmp_path):
    """A family on a robot the paper never used, declared in <folder>/tasks/<name>.yaml (its
    source untrained: the script's SAC training is `test_scripts.py`'s)."""
    folder = tmp_path / "my_configs"
    (folder / "tasks").mkdir(parents=True)
    (folder / "tasks" / "walker_mass.yaml").write_text(FAMILY)
    assert load_task_file(folder / "tasks" / "walker_mass.yaml") == [
        "walker/mass/source",
        "walker/mass/T1",
    ]
    assert "walker/mass/T1" in list_tasks()
    family = [f"hydra.searchpath=[file://{folder}]", "tasks=walker_mass"]
    source, *_ = untrained_checkpoint(tmp_path / "source.pt", "walker/mass/source")
    target = tmp_path / "target"
    done = run_script("apt.py", target, *family, "task=walker/mass/T1", f"source={source}")
    assert "tau_return" in done.stdout
    assert int(float(read_metrics(target)[-1]["frames"])) == 300
