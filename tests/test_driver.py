"""The `Driver`: K runs in one loop, batched collection, independent runs, interrupts."""

from __future__ import annotations

import json
import math
import os
import signal
import warnings
from dataclasses import replace
from importlib import metadata
from pathlib import Path

import pytest
import torch
from helpers import untrained_halfcheetah_checkpoint
from test_scripts import read_metrics

from aptrl_torchrl import load_source, make_env
from aptrl_torchrl.actor_choice import EpisodeLedger
from aptrl_torchrl.run import (
    CollectSettings,
    Driver,
    EvalSettings,
    LogSettings,
    OptimSettings,
    Run,
    RunSettings,
    SACSettings,
    build_apt_loss,
    build_sac_loss,
    make_updater,
)
from aptrl_torchrl.run.settings import ChoiceSettings

TASK = "halfcheetah/damping/T1"
SAC = SACSettings(hidden=(32, 32))


def settings(seed: int, total_frames: int = 250, **collect) -> RunSettings:
    return RunSettings(
        task=TASK,
        seed=seed,
        collect=CollectSettings(total_frames, 50, init_random_frames=100, **collect),
        optim=OptimSettings(batch_size=16, buffer_size=10_000),
        eval=EvalSettings(interval=100, episodes=1, max_steps=50),
        log=LogSettings(wandb_mode="disabled"),
    )


def sac_run(folder: Path, seed: int, **collect) -> Run:
    env = make_env(TASK, seed=seed)
    torch.manual_seed(seed)
    loss, actor = build_sac_loss(env, SAC)
    return Run(settings(seed, **collect), folder, loss, actor, env=env)


def actor_weights(result) -> dict[str, torch.Tensor]:
    return torch.load(result.folder / "checkpoint.pt", weights_only=False)["actor"]


@pytest.mark.parametrize("fast", [True, False])
def test_a_run_next_to_another_equals_the_run_alone(tmp_path, fast):
    """Seed 1 trained next to seed 0 ends where it ends trained alone (up to float rounding)."""
    pair = [sac_run(tmp_path / "pair" / f"seed{s}", s) for s in (0, 1)]
    pair_results = Driver([make_updater(pair, fast)], progress_bar=False).train()
    alone = Driver([make_updater([sac_run(tmp_path / "alone", 1)], fast)], progress_bar=False)
    (single,) = alone.train()
    paired = pair_results[1]
    assert paired.summary["seed"] == 1 and pair_results[0].summary["seed"] == 0
    assert paired.summary["updates"] == single.summary["updates"] == 200
    assert [r["frames"] for r in paired.rows] == [r["frames"] for r in single.rows]
    assert [r["frames"] for r in paired.rows] == [0, 100, 200, 250]
    assert paired.rows[0]["eval_return"] == single.rows[0]["eval_return"]
    assert {"env", "update", "eval"} <= set(paired.summary["driver_seconds"])
    assert paired.summary["versions"]["mujoco"] == metadata.version("mujoco")  # physics
    for folder in (tmp_path / "pair", tmp_path / "pair" / "seed0", tmp_path / "alone"):
        assert (folder / "curves.png").stat().st_size > 1000  # each run's and the seeds' figure
    # Eager: the same run bit for bit (its own loss, optimiser and streams). Fused: up to float
    # rounding (ensembles of other sizes round some ops differently, and training amplifies
    # it; measured: returns within 4e-5 relative, weights within 6e-4 after 200 updates).
    paired_returns = [r["eval_return"] for r in paired.rows]
    single_returns = [r["eval_return"] for r in single.rows]
    same, alone = actor_weights(paired), actor_weights(single)
    if fast:
        assert paired_returns == pytest.approx(single_returns, rel=2e-4)
        for key, value in alone.items():
            torch.testing.assert_close(same[key], value, rtol=0, atol=5e-3)
    else:
        assert paired_returns == single_returns
        assert all(torch.equal(same[key], value) for key, value in alone.items())


def test_each_run_collects_its_own_trajectory(tmp_path):
    """The batched envs keep the runs apart: each buffer holds one env's consecutive steps."""
    runs = [sac_run(tmp_path / f"seed{s}", s) for s in (0, 1)]
    driver = Driver([make_updater(runs)], progress_bar=False)
    batch = driver.collect(20)
    assert batch.shape == (2, 20)
    torch.testing.assert_close(batch["next", "observation"][:, :-1], batch["observation"][:, 1:])
    assert not torch.allclose(batch["observation"][0], batch["observation"][1])
    driver.step()
    assert [len(run.buffer) for run in runs] == [50, 50]
    assert [run.frames for run in runs] == [50, 50]


def test_runs_of_one_driver_share_their_frame_schedule(tmp_path):
    a, b = sac_run(tmp_path / "a", 0), sac_run(tmp_path / "b", 1, total_frames=300)
    with pytest.raises(ValueError, match="same collect"):
        make_updater([a, b])
    with pytest.raises(ValueError, match="lockstep"):
        Driver([make_updater([a]), make_updater([b])])
    with pytest.raises(ValueError, match="own folder"):
        Driver([make_updater([sac_run(tmp_path, 0), sac_run(tmp_path, 1)])])


class StopAt:
    """A driver hook that sends SIGTERM once the runs reach `frames`."""

    run = None

    def __init__(self, runs: list[Run], frames: int) -> None:
        self.runs, self.frames, self.fired = runs, frames, False

    def update(self) -> None:
        if not self.fired and self.runs[0].frames >= self.frames:
            self.fired = True
            os.kill(os.getpid(), signal.SIGTERM)

    def summary(self) -> dict:
        return {}


def test_sigterm_keeps_every_run(tmp_path):
    """SIGTERM in the middle: the driver stops after the batch, and each run still gets its
    final eval, checkpoint and summary."""
    runs = [sac_run(tmp_path / f"seed{s}", s, total_frames=1000) for s in (0, 1)]
    results = Driver([make_updater(runs)], [StopAt(runs, 300)], progress_bar=False).train()
    for result in results:
        assert result.interrupted
        summary = json.loads((result.folder / "summary.json").read_text())
        assert summary["frames"] == 300
        assert (result.folder / "checkpoint.pt").exists()


def test_apt_script_with_seeds_writes_loadable_runs(tmp_path, capsys):
    from helpers import launch_in_process
    from test_scripts import TINY

    assert launch_in_process("apt", tmp_path, [*TINY, "seeds=[3,4]", "tau.mode=off"]) is None
    stdout = capsys.readouterr().out
    for seed in (3, 4):
        run_dir = Path(tmp_path) / f"seed{seed}"
        assert f"Run folder: {run_dir.resolve()}" in stdout
        rows = read_metrics(run_dir)
        assert [int(float(r["frames"])) for r in rows] == [0, 150, 300]
        actor, info = load_source(run_dir / "checkpoint.pt", make_env("halfcheetah/damping/T1"))
        assert info["metadata"]["seed"] == seed


def test_device_setting_is_checked_and_auto_falls_back_to_the_cpu(tmp_path):
    from aptrl_torchrl.run import resolve_device

    assert resolve_device("auto") == torch.device("cuda" if torch.cuda.is_available() else "cpu")
    with pytest.raises(ValueError, match="cpu, cuda or auto"):
        resolve_device("tpu")
    if not torch.cuda.is_available():
        with pytest.raises(ValueError, match="no CUDA device"):
            resolve_device("cuda")
    env = make_env(TASK, seed=0)
    loss, actor = build_sac_loss(env, SAC)
    run = Run(replace(settings(0, total_frames=150), device="auto"), tmp_path, loss, actor, env=env)
    (result,) = Driver([make_updater([run])], progress_bar=False).train()
    assert run.device == resolve_device("auto")
    assert result.summary["frames"] == 150


def test_a_given_buffer_is_kept_even_while_empty(tmp_path):
    """An empty buffer has len() 0: the run must still use it, not its default one."""
    from aptrl_torchrl.run.repaint_updater import minibatch_buffer

    env = make_env(TASK, seed=0)
    loss, actor = build_sac_loss(env, SAC)
    buffer = minibatch_buffer(100, 10)
    run = Run(settings(0), tmp_path, loss, actor, env=env, buffer=buffer)
    assert run.buffer is buffer


def constant_source(path: Path, action: float = 0.5) -> Path:
    """A source checkpoint whose actor outputs `action` in every dimension, with a tiny scale."""
    untrained_halfcheetah_checkpoint(path, hidden=(16, 16))
    checkpoint = torch.load(path, weights_only=False)
    last = sorted(k for k in checkpoint["actor"] if k.endswith("weight"))[-1]
    bias = last.replace("weight", "bias")
    checkpoint["actor"][last].zero_()
    half = checkpoint["actor"][bias].shape[0] // 2
    checkpoint["actor"][bias][:half] = torch.atanh(torch.tensor(action))
    checkpoint["actor"][bias][half:] = -30.0  # the scale's lower bound
    torch.save(checkpoint, path)
    return path


@pytest.mark.parametrize("fast", [True, False])
def test_apt_warm_up_acts_with_the_source_first(tmp_path, fast):
    """`source_frames=50`: frames 0-49 are the source's actions, 50-99 uniform at random."""
    source = constant_source(tmp_path / "source.pt")
    env = make_env(TASK, seed=0)
    loss, actor = build_apt_loss(env, source, SAC, sync_source=False)
    run_settings = replace(
        settings(0, total_frames=150, source_frames=50), optim=OptimSettings(utd=0)
    )
    run = Run(run_settings, tmp_path / "run", loss, actor, env=env)
    Driver([make_updater([run], fast)], progress_bar=False).train()
    actions = run.buffer.storage._storage["action"][:100]
    torch.testing.assert_close(actions[:50], torch.full_like(actions[:50], 0.5), atol=0.05, rtol=0)
    assert (actions[50:] - 0.5).abs().max() > 0.5  # uniform in [-1, 1]
    with pytest.raises(ValueError, match="cannot exceed init_random_frames"):
        CollectSettings(1000, 50, init_random_frames=100, source_frames=200)


def test_fused_runs_are_evaluated_in_one_call_with_their_torchrl_actors_returns(tmp_path):
    """A fused updater's targets and sources act through one ensemble call per step in the
    Driver's evaluation; actions and returns equal the torchrl actors' called one by one."""
    from torchrl.envs.utils import ExplorationType, set_exploration_type

    from aptrl_torchrl.run.evaluation import evaluate_policies

    untrained_halfcheetah_checkpoint(tmp_path / "source.pt", hidden=(16, 16))
    runs = []
    for seed in (0, 1):
        env = make_env(TASK, seed=seed)
        torch.manual_seed(seed)
        loss, actor = build_apt_loss(env, tmp_path / "source.pt", SAC)  # the source is updated
        source = loss.source_actor_network
        folder = tmp_path / f"s{seed}"
        runs.append(Run(settings(seed, 200), folder, loss, actor, env=env, source_actor=source))
    driver = Driver([make_updater(runs)], progress_bar=False)
    driver.train()
    groups = driver._batched_actions()
    assert [rows for rows, _ in groups] == [[0, 1], [2, 3]]  # targets, then sources

    observation = torch.randn(2, 3, runs[0].env.observation_spec["observation"].shape[-1])
    with set_exploration_type(ExplorationType.DETERMINISTIC):
        for (_, act), source in zip(groups, (None, 0), strict=True):
            one_by_one = [
                run.evaluator.policy_of(source)(run.env.reset().set("observation", obs))["action"]
                for run, episode_obs in zip(runs, observation, strict=True)
                for obs in episode_obs
            ]
            torch.testing.assert_close(act(observation), torch.stack(one_by_one).view(2, 3, -1))

    s = runs[0].settings.eval
    policies = [run.evaluator.policy_of(source) for run, source in driver.evaluated]
    args = (make_env(TASK, num_envs=len(policies) * 2), policies, 2, s.seed, 50)
    batched = evaluate_policies(*args, batched_actions=groups)
    torch.testing.assert_close(batched, evaluate_policies(*args), rtol=1e-5, atol=1e-4)
    assert batched[0].ne(batched[2]).all()  # the target and its (updated) source differ


@pytest.mark.skipif(not torch.cuda.is_available(), reason="needs CUDA")
@pytest.mark.parametrize("fast", [True, False])
def test_runs_train_on_cuda(tmp_path, fast):
    """`device=cuda`: the updates run on the GPU (the envs on the CPU) and the run trains."""
    runs = []
    for seed in (0, 1):
        env = make_env(TASK, seed=seed)
        torch.manual_seed(seed)
        loss, actor = build_sac_loss(env, SAC)
        cuda = replace(settings(seed), device="cuda")
        runs.append(Run(cuda, tmp_path / f"seed{seed}", loss, actor, env=env))
    results = Driver([make_updater(runs, fast)], progress_bar=False).train()
    assert all(r.summary["updates"] == 200 for r in results)
    assert next(runs[0].loss.parameters()).device.type == "cuda"
    assert all(torch.isfinite(torch.tensor(r.rows[-1]["eval_return"])) for r in results)


WORTH = ChoiceSettings(rule="worth")


def worth_run(folder: Path, source: Path, **collect) -> Run:
    """An APT-RL run that chooses its behaviour and deployed policy by worth."""
    env = make_env(TASK, seed=0)
    torch.manual_seed(0)
    loss, actor = build_apt_loss(env, source, SAC)
    run_settings = replace(settings(0, total_frames=150, **collect), choice=WORTH)
    return Run(run_settings, folder, loss, actor, env=env, source_actor=loss.source_actor_network)


@pytest.mark.parametrize("fast", [True, False])
def test_the_actor_worth_more_acts_from_the_start_of_an_episode(tmp_path, fast):
    """`WorthChoice`: at an episode's start the source acts if A_S - A_T > 0; the choice
    holds until the next episode starts."""
    run = worth_run(tmp_path / "run", constant_source(tmp_path / "source.pt"))
    updater = make_updater([run], fast)
    run.frames = 1000  # after the warm-up
    state = run.env.reset().unsqueeze(0)

    def acts_as_source(is_init: bool, worth: float) -> bool:
        run.choice.worths = [worth]
        state["is_init"] = torch.full_like(state["done"], is_init)
        action = updater.act(state.clone())["action"]
        return bool((action - 0.5).abs().max() < 0.05)  # the constant source's action

    assert acts_as_source(True, 1.0)
    assert acts_as_source(False, -1.0)  # the episode goes on with the source
    assert not acts_as_source(True, -1.0)
    assert not acts_as_source(False, 1.0)
    assert run.choice.acted == {"frames": 4, "source": 2}


@pytest.mark.parametrize("fast", [True, False])
def test_each_sources_warm_up_block_starts_from_a_reset(tmp_path, fast):
    """Two sources (constant actions 0.5, -0.5), `source_frames=100`: frames 0-49 are source
    0's, 50-99 source 1's, and the episode is truncated (not terminated) after frame 49, so
    that source 1 starts from a reset; a scratch SAC run in the same driver is not cut."""
    sources = [constant_source(tmp_path / f"s{i}.pt", a) for i, a in enumerate((0.5, -0.5))]
    env = make_env(TASK, seed=0)
    loss, actor = build_apt_loss(env, sources, SAC, sync_source=False)
    run_settings = replace(
        settings(0, total_frames=150, source_frames=100), optim=OptimSettings(utd=0)
    )
    run = Run(run_settings, tmp_path / "apt", loss, actor, env=env, source_actor=loss.source_actors)
    sac_env = make_env(TASK, seed=1)
    sac_loss, sac_actor = build_sac_loss(sac_env, SAC)
    sac_settings = replace(run_settings, seed=1)
    sac = Run(sac_settings, tmp_path / "sac", sac_loss, sac_actor, env=sac_env)
    Driver([make_updater([run], fast), make_updater([sac], fast)], progress_bar=False).train()
    frames = run.buffer.storage._storage[:150]
    actions = frames["action"]
    assert (actions[:50] - 0.5).abs().max() < 0.05  # source 0
    assert (actions[50:100] + 0.5).abs().max() < 0.05  # source 1
    truncated = frames["next", "truncated"].reshape(-1)
    assert truncated.nonzero().reshape(-1).tolist() == [49]
    assert not frames["next", "terminated"].any()
    assert frames["is_init"].reshape(-1).nonzero().reshape(-1).tolist() == [0, 50]
    assert frames["next", "episode_reward"][50] == frames["next", "reward"][50]
    assert not torch.equal(frames["next", "observation"][49], frames["observation"][50])
    assert not sac.buffer.storage._storage[:150]["next", "truncated"].any()
    assert run.choice.ledger.last_return("source") == pytest.approx(
        frames["next", "reward"][:50].sum().item(), rel=1e-5
    )


@pytest.mark.parametrize("fast", [True, False])
def test_of_several_sources_the_one_of_largest_beta_acts_if_worth_more(tmp_path, fast):
    """Two sources (constant actions 0.5 and -0.5): the source of the larger beta_i acts when
    its A_S - A_T > 0, even where the other's worth is larger (its beta capped by its guard)."""
    sources = [constant_source(tmp_path / f"s{i}.pt", a) for i, a in enumerate((0.5, -0.5))]
    env = make_env(TASK, seed=0)
    torch.manual_seed(0)
    loss, actor = build_apt_loss(env, sources, SAC)
    run_settings = replace(settings(0, total_frames=150), choice=WORTH)
    run = Run(run_settings, tmp_path / "run", loss, actor, env=env, source_actor=loss.source_actors)
    updater = make_updater([run], fast)
    run.frames = 1000  # after the warm-up
    state = run.env.reset().unsqueeze(0)
    state["is_init"] = torch.ones_like(state["done"])

    def action(worths, betas) -> torch.Tensor:
        run.choice.worths, run.choice.betas = worths, betas
        return updater.act(state.clone())["action"]

    assert (action([3.0, 1.0], [0.0, 2.0]) + 0.5).abs().max() < 0.05  # source 1 acts
    assert (action([1.0, 3.0], [2.0, 0.5]) - 0.5).abs().max() < 0.05  # source 0 acts
    target = action([3.0, -1.0], [0.0, 2.0])  # source 1's worth is below the target actor's
    assert (target + 0.5).abs().max() > 0.05 and run.choice.acting == "target"


def test_the_deployed_policy_is_the_source_while_it_earns_more(tmp_path):
    """`WorthChoice`: eval_return and the checkpoint are the source's while its recent
    training frames earned at least the target actor's reward per step (before the target
    actor acted, the random warm-up's; before any frame, the source's); both returns are
    logged."""
    run = worth_run(tmp_path / "run", constant_source(tmp_path / "source.pt"))
    target, source = torch.tensor([1.0, 3.0]), torch.tensor([10.0, 30.0])
    cases = (
        ({}, source),
        ({"source": -5.0, "random": -0.1}, target),
        ({"source": 5.0, "random": -0.1}, source),
        ({"source": 5.0, "random": -0.1, "target": 7.0}, target),  # target's frames count first
    )
    for rewards, deployed in cases:
        run.choice.ledger = EpisodeLedger()
        run.choice.ledger.frames = len(rewards)  # frames observed: the rule decides
        for actor, reward in rewards.items():
            run.choice.ledger.rewards[actor].append(reward)
        row = run.evaluate(target, source)
        assert row["eval_return"] == deployed.mean().item()
        assert (row["target_eval_return"], row["source_eval_return"]) == (2.0, 20.0)
        assert row["deployed_source"] == float(deployed is source)
        checkpoint = torch.load(run.folder / "checkpoint.pt", weights_only=False)
        saved = load_source(run.folder / "checkpoint.pt")[0]
        assert checkpoint["metadata"]["deployed"] == ("source" if deployed is source else "target")
        obs = torch.randn(3, run.env.observation_spec["observation"].shape[-1])
        expected = run.source_actor if deployed is source else run.actor
        with torch.no_grad():
            torch.testing.assert_close(saved.module[0](obs), expected.module[0](obs))
    env = make_env(TASK, seed=0)
    sac_loss, sac_actor = build_sac_loss(env, SAC)
    with pytest.raises(ValueError, match="no source actor"):
        Run(replace(settings(0), choice=WORTH), tmp_path / "sac", sac_loss, sac_actor, env=env)


# a 200-frame warm-up acted by the sources, in probes of 50 frames, then 50 frames after it
PROBES_OF_50 = {
    "total_frames": 250,
    "init_random_frames": 200,
    "source_frames": 200,
    "source_probe_frames": 50,
}


def probe_run(folder: Path, actions: tuple[float, ...], utd: float = 1.0, **collect) -> Run:
    """An APT-RL run from constant-action sources (`actions`, one source each) with probes
    in its warm-up (`CollectSettings` `collect`, 50 frames per batch)."""
    paths = [constant_source(folder / f"s{i}.pt", a) for i, a in enumerate(actions)]
    env = make_env(TASK, seed=0)
    loss, actor = build_apt_loss(env, paths if len(paths) > 1 else paths[0], SAC, sync_source=False)
    run_settings = replace(
        settings(0),
        collect=CollectSettings(frames_per_batch=50, **collect),
        optim=OptimSettings(utd=utd),
    )
    sources = loss.source_actors if len(paths) > 1 else loss.source_actor_network
    return Run(run_settings, folder / "apt", loss, actor, env=env, source_actor=sources)


@pytest.mark.parametrize("fast", [True, False])
def test_with_probes_the_best_source_plays_the_rest_of_the_warm_up(tmp_path, fast):
    """Two sources (constant actions -0.5 then 0.5; on damping T1 the forward 0.5 earns more),
    `source_frames=200`, `source_probe_frames=50`: frames 0-49 are source 0's, 50-99 source
    1's, 100-199 the better one's (source 1); each probe ends truncated, and so does the
    warm-up's last episode, so the actor after it starts from a reset."""
    run = probe_run(
        tmp_path,
        (-0.5, 0.5),
        utd=0,
        **PROBES_OF_50,
    )
    Driver([make_updater([run], fast)], progress_bar=False).train()
    frames = run.buffer.storage._storage[:250]
    actions = frames["action"]
    probe_rates = [frames["next", "reward"][b : b + 50].mean().item() for b in (0, 50)]
    assert probe_rates[1] > probe_rates[0]  # the forward source earns more per step
    assert (actions[:50] + 0.5).abs().max() < 0.05  # source 0's probe
    assert (actions[50:200] - 0.5).abs().max() < 0.05  # source 1's probe and the rest
    truncated = frames["next", "truncated"].reshape(-1)
    assert truncated.nonzero().reshape(-1).tolist() == [49, 99, 199]
    assert frames["is_init"].reshape(-1).nonzero().reshape(-1).tolist() == [0, 50, 100, 200]
    assert run.choice.ledger.best_source() == 1


@pytest.mark.parametrize("fast", [True, False])
def test_the_probes_choice_survives_a_resume(tmp_path, fast):
    """The source chosen after the probes is `WarmupSchedule.after_probes`, saved with the
    run: a run reloaded after the probes goes on with it, whatever the ledger says by then."""
    run = probe_run(
        tmp_path,
        (-0.5, 0.5),
        **PROBES_OF_50,
    )
    run.choice.warmup.after_probes = 1
    state = run.state_dict()
    run.choice.warmup.after_probes = 0
    run.load_state_dict(state)
    updater = make_updater([run], fast)
    run.frames = 150  # after the probes, within the warm-up
    action = updater.act(run.env.reset().unsqueeze(0))["action"]
    assert (action - 0.5).abs().max() < 0.05  # source 1, kept


def test_probes_must_fit_the_batches():
    """A probe that ends within a batch is refused: its rewards would not be in yet when the
    best source is chosen."""
    with pytest.raises(ValueError, match="multiple of frames_per_batch"):
        CollectSettings(1000, 50, init_random_frames=200, source_frames=200, source_probe_frames=60)
    with pytest.raises(ValueError, match="source_probe_frames"):
        CollectSettings(1000, 50, init_random_frames=200, source_probe_frames=0)


def test_probes_that_do_not_fit_do_not_run_and_say_so(tmp_path):
    """Two probes of 100 frames (the source's, random actions') fill `source_frames=200`: no
    probe runs, the source acts in all of them, and a warning says why (a short warm-up under
    `apt.py`'s default is a budget, not an error); with no source-acted frames (the warm-up all
    random already) the option has nothing to do, and nothing is said."""
    too_long = PROBES_OF_50 | {"source_probe_frames": 100}
    with pytest.warns(UserWarning, match="2 warm-up probes of 100 frames do not fit"):
        run = probe_run(tmp_path, (0.5,), **too_long, random_probe=True)
    assert run.choice.warmup.probe_frames is None
    assert [run.choice.warmup.block(frame) for frame in (0, 199)] == [0, 0]  # the source's
    all_random = too_long | {"source_frames": 0}
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        run = probe_run(tmp_path, (0.5,), **all_random, random_probe=True)
    assert run.choice.warmup.probe_frames is None


@pytest.mark.parametrize("fast", [True, False])
def test_a_random_probe_measures_one_source_and_plays_the_rest_if_it_earns_more(tmp_path, fast):
    """One source (constant action 0.5), `random_probe`: frames 0-49 are the source's, 50-99
    uniform at random, 100-199 whichever earned more per step in its probe; the random
    frames give the return guard a reference before the target actor acts."""
    run = probe_run(
        tmp_path,
        (0.5,),
        utd=0,
        **PROBES_OF_50,
        random_probe=True,
    )
    Driver([make_updater([run], fast)], progress_bar=False).train()
    frames = run.buffer.storage._storage[:250]
    actions, rewards = frames["action"], frames["next", "reward"]
    assert (actions[:50] - 0.5).abs().max() < 0.05  # the source's probe
    assert (actions[50:100] - 0.5).abs().max() > 0.5  # random actions' probe
    source_won = rewards[:50].mean() >= rewards[50:100].mean()
    rest_is_source = bool((actions[100:200] - 0.5).abs().max() < 0.05)
    assert rest_is_source == bool(source_won)
    assert run.choice.warmup.after_probes == (0 if source_won else 1)
    assert frames["is_init"].reshape(-1).nonzero().reshape(-1).tolist() == [0, 50, 100, 200]
    assert math.isfinite(run.choice.ledger.source_rate_gap(0))  # measured against the random frames


def test_the_best_candidate_is_random_actions_where_they_earned_more(tmp_path):
    """`WarmupSchedule._best_candidate`: with `random_probe` the random actions (candidate S)
    win where their probe earned more per step than every source's; without it the best
    source does."""
    run = probe_run(
        tmp_path,
        (-0.5, 0.5),
        total_frames=1000,
        init_random_frames=500,
        source_frames=500,
        source_probe_frames=50,
        random_probe=True,
    )
    ledger, warmup = run.choice.ledger, run.choice.warmup
    for actor_name, rate in (("source", -2.0), ("source1", 1.0), ("random", 3.0)):
        ledger.rewards[actor_name].extend([rate] * 50)
    assert warmup._best_candidate(ledger) == 2  # random actions
    ledger.rewards["random"].clear()
    ledger.rewards["random"].extend([0.5] * 50)
    assert warmup._best_candidate(ledger) == 1  # the better source
    with pytest.raises(ValueError, match="random_probe needs source_probe_frames"):
        CollectSettings(1000, 50, init_random_frames=500, random_probe=True)


def test_fused_and_eager_apt_runs_give_the_same_curves(tmp_path):
    """apt.py's defaults, a whole 200-frame run per updater (in process): the fused update's
    eval curve equals the eager torchrl losses'. The eager reference draws from the fused
    path's streams, so this checks minibatches, noise, the update schedule, the choice of
    actors and the write-back together: to 1e-5 through the first 50 updates and the batch
    they act in; after that float rounding grows (the dynamics and training amplify it: 3e-4
    after 100 updates, 6e-4 after 150), within 1e-2 (draws from other streams: 2e-2)."""
    from helpers import launch_in_process
    from test_scripts import TINY

    source, *_ = untrained_halfcheetah_checkpoint(tmp_path / "source.pt")
    options = [*TINY, f"source={source}", "task=halfcheetah/damping/T1", "tau.mode=off"]
    options += ["collector.total_frames=200", "eval.interval=50"]
    curves = {}
    for fast in ("true", "false"):
        assert launch_in_process("apt", tmp_path / fast, [*options, f"fast={fast}"]) is None
        curves[fast] = read_metrics(tmp_path / fast)
    assert [r["frames"] for r in curves["true"]] == ["0", "50", "100", "150", "200"]
    assert [r["updates"] for r in curves["true"]] == [r["updates"] for r in curves["false"]]
    assert [r["deployed_source"] for r in curves["true"]] == [
        r["deployed_source"] for r in curves["false"]
    ]
    for key in ("eval_return", "target_eval_return", "source_eval_return"):
        fused = [float(r[key]) for r in curves["true"]]
        eager = [float(r[key]) for r in curves["false"]]
        assert fused[:3] == pytest.approx(eager[:3], rel=1e-5, abs=1e-5), key
        assert fused[3:] == pytest.approx(eager[3:], rel=1e-2), key


def test_apt_runs_log_where_their_two_actors_part(tmp_path):
    """Each eval row of an APT-RL run: the mean gap between the target actor's and the
    source's deterministic actions on the states each visits, and each one's episode length."""
    source, *_ = untrained_halfcheetah_checkpoint(tmp_path / "source.pt")
    env = make_env(TASK, seed=0)
    loss, actor = build_apt_loss(env, source, SAC)
    run = Run(
        settings(0, 150),
        tmp_path / "run",
        loss,
        actor,
        env=env,
        source_actor=loss.source_actor_network,
    )
    Driver([make_updater([run])], progress_bar=False).train()
    rows = read_metrics(tmp_path / "run")
    for key in ("action_gap_target_states", "action_gap_source_states"):
        gaps = [float(r[key]) for r in rows]
        assert all(0 < g < 2 for g in gaps), (key, gaps)
    for row in rows:  # 50-step episodes (eval.max_steps): HalfCheetah never ends one early
        assert float(row["target_eval_length"]) == float(row["source_eval_length"]) == 50
        assert float(row["eval_length"]) == 50
