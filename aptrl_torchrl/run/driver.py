"""`Driver`: the training loop, once, for N runs in one process.

Each run belongs to one updater (`updaters.py`); all runs step in lockstep, batch by batch:

1. collect: the runs' envs step as one batched env (`collection_env`: one gymnasium vector
   env under torchrl when they are `make_env` envs of one task); each frame, every updater
   writes its runs' actions in one call (the fused updater: one batched actor call);
2. observe: each run's batch goes to its updater (its replay buffer);
3. update: every updater does its round of updates (after the warm-up);
4. evaluate, when due: the updaters write their weights into the torchrl modules, every
   policy's episodes step together in one vector env per task, every run is logged and
   checkpointed, then the tau hooks read the runs' metrics.

Scratch SAC next to APT-RL is a sibling run in the same driver (its own updater), so tau is
read from two runs' metrics at each evaluation. Ctrl-C or SIGTERM stops after the current
batch, without evaluating (schedulers kill soon after their SIGTERM): each run's summary is
written and, with a resume file, the driver's state at that batch, so that a resumed run
continues from it with no row lost or added; the checkpoint is the last evaluation's.
"""

from __future__ import annotations

import signal
import time
import warnings
from collections import defaultdict
from collections.abc import Callable, Sequence
from functools import partial
from pathlib import Path
from typing import Any

import torch
from tensordict import TensorDictBase
from torchrl.envs import EnvBase, SerialEnv
from tqdm import tqdm

from ..analysis.curves import plot_run, plot_seeds
from ..run_layout import seed_folder
from ..tasks import make_env, vectorize
from . import resume
from .evaluation import BatchedActions, EvalMeasures, evaluate_policies
from .run import Run, RunResult
from .updaters import Updater


class StopNow(Exception):
    """A second Ctrl-C / SIGTERM: stop at the next safe point (between two env steps or two
    updates), without the final evaluation."""


class NonFiniteLossError(RuntimeError):
    """A loss term of a run became NaN or inf."""


def train_interruptibly(
    train: Callable[[], None], request_stop: Callable[[], None], stop_now: Callable[[], None]
) -> int:
    """Run `train()`; returns the number of the signal that stopped it (0: none).

    The first Ctrl-C or SIGTERM calls `request_stop()` (stop after the current batch); a
    further one calls `stop_now()`, after which `train` raises `StopNow` at its next safe point.
    A signal never interrupts an update halfway.
    """
    received: list[int] = []

    def handler(signum: int, frame: Any) -> None:
        received.append(signum)
        (request_stop if len(received) == 1 else stop_now)()

    previous = {sig: signal.signal(sig, handler) for sig in (signal.SIGINT, signal.SIGTERM)}
    try:
        train()
    except StopNow:
        pass
    finally:
        for sig, old_handler in previous.items():
            signal.signal(sig, old_handler)
    return received[0] if received else 0


def check_finite(run: Run, losses: TensorDictBase) -> None:
    """Raise `NonFiniteLossError` naming the first non-finite loss term of `run`."""
    for key, value in losses.items():
        if not torch.isfinite(value).all():
            raise NonFiniteLossError(
                f"{key} of {run} became {value.flatten()[0].item()} in the updates at "
                f"{run.frames} frames: training stopped; the last good checkpoint is kept."
            )


def batched(envs: Sequence[EnvBase]) -> SerialEnv:
    """The given envs as one torchrl `SerialEnv` (each keeps its own seed and transforms)."""
    return SerialEnv(len(envs), [lambda env=env: env for env in envs])


def collection_env(envs: Sequence[EnvBase]) -> EnvBase:
    """The runs' training envs as one env of batch size [N]: `make_env` envs of one task step
    in one gymnasium vector env (`vectorize`, the same transitions as alone); any other envs
    step as a torchrl `SerialEnv`."""
    return vectorize(envs) or batched(envs)


class Driver:
    """Steps the runs of `updaters` together; `relative_transfer` hooks compute tau.

    `timings` accumulates seconds spent collecting (`env`: env steps and acting), in the replay
    buffers (`buffer`), in the updates (`update`), in evaluations (`eval`) and in writing the
    resume file (`resume`: at every evaluation when `resume_file` is given, with
    `resume_extra`, e.g. the launch config); each run's `summary.json` keeps them as
    `driver_seconds` (of this process: a resumed job counts from its resume).
    """

    def __init__(
        self,
        updaters: Sequence[Updater],
        relative_transfer: Sequence[Any] = (),
        progress_bar: bool = True,
        resume_file: str | Path | None = None,
        resume_extra: dict[str, Any] | None = None,
    ) -> None:
        self.updaters = list(updaters)
        self.runs: list[Run] = [run for updater in self.updaters for run in updater.runs]
        self._rows: list[tuple[Updater, slice]] = []  # each updater's runs in the batched env
        start = 0
        for updater in self.updaters:
            self._rows.append((updater, slice(start, start + len(updater.runs))))
            start += len(updater.runs)
        self._check(self.runs)
        self.relative_transfer = list(relative_transfer)
        self.progress_bar = progress_bar
        collect = self.runs[0].settings.collect
        self.total_frames, self.frames_per_batch = collect.total_frames, collect.frames_per_batch
        self.env = collection_env([run.env for run in self.runs])
        # every run's policy, then every source: each task's policies x episodes in one env
        # (run, None): its policy; (run, i): its source i
        self.evaluated: list[tuple[Run, int | None]] = [(run, None) for run in self.runs]
        sources = max((len(run.source_actors) for run in self.runs), default=0)
        for i in range(sources):
            self.evaluated += [(run, i) for run in self.runs if len(run.source_actors) > i]
        episodes = self.runs[0].settings.eval.episodes
        self.eval_groups: list[tuple[list[int], EnvBase]] = []  # rows of `evaluated`, env
        for task in dict.fromkeys(run.settings.task for run in self.runs):
            rows = [i for i, (run, _) in enumerate(self.evaluated) if run.settings.task == task]
            self.eval_groups.append((rows, make_env(task, num_envs=len(rows) * episodes)))
        self._state: TensorDictBase | None = None
        self.timings: dict[str, float] = defaultdict(float)
        self.stop_requested = False
        self.stopping_now = False
        self.stop_signal = 0  # the signal that stopped the last `train` (0: none)
        self.resume_file = None if resume_file is None else Path(resume_file)
        self.resume_extra = resume_extra or {}

    @staticmethod
    def _check(runs: Sequence[Run]) -> None:
        if not runs:
            raise ValueError("A Driver needs at least one run.")
        first = runs[0].settings
        for run in runs[1:]:
            s = run.settings
            if (s.collect.total_frames, s.collect.frames_per_batch) != (
                first.collect.total_frames,
                first.collect.frames_per_batch,
            ) or s.eval != first.eval:
                raise ValueError(
                    "Runs of one driver step in lockstep: they need equal total_frames, "
                    f"frames_per_batch and eval settings ({runs[0]} and {run} differ)."
                )
        folders = [run.folder.resolve() for run in runs]
        if len(set(folders)) != len(folders):
            raise ValueError(f"Each run needs its own folder, got {folders}.")

    @property
    def frames(self) -> int:
        return min(run.frames for run in self.runs)

    def request_stop(self) -> None:
        """Stop `train` after the current batch (Ctrl-C, SIGTERM)."""
        self.stop_requested = True

    def stop_now(self) -> None:
        """Stop `train` at the next safe point (a second Ctrl-C or SIGTERM)."""
        self.stopping_now = True

    def safe_point(self) -> None:
        """Between two env steps or two updates: raise `StopNow` if asked to."""
        if self.stopping_now:
            raise StopNow

    # -- one batch ------------------------------------------------------------------------
    def _act(self, tensordict: TensorDictBase) -> TensorDictBase:
        if len(self.updaters) == 1:
            return self.updaters[0].act(tensordict)
        actions = [updater.act(tensordict[rows])["action"] for updater, rows in self._rows]
        tensordict["action"] = torch.cat(actions)
        return tensordict

    def collect(self, frames: int) -> TensorDictBase:
        """`frames` steps of every run's env: the transitions [N, frames]. Where an updater
        ends its runs' episodes (`Updater.ends_episodes`), they are truncated and reset."""
        if self._state is None:
            self._state = self.env.reset()
        steps = []
        for _ in range(frames):
            self.safe_point()
            transition, self._state = self.env.step_and_maybe_reset(self._act(self._state))
            ends = [(rows, updater.ends_episodes()) for updater, rows in self._rows]
            if any(end for _, end in ends):
                mask = torch.zeros(len(self.runs), dtype=torch.bool)
                for rows, end in ends:
                    mask[rows] = end
                self._state = self._truncate(transition, self._state, mask)
            steps.append(transition)
        return torch.stack(steps, dim=1)

    def _truncate(
        self, transition: TensorDictBase, state: TensorDictBase, ends: torch.Tensor
    ) -> TensorDictBase:
        """End the episodes of the `ends` rows [N] at `transition` as a time limit does
        (``truncated``: the next state is still bootstrapped) and reset them; the state to act
        from next. Rows whose episode ended at this step anyway are left alone."""
        done = transition["next", "done"]
        mask = ends.view_as(done) & ~done
        for key in ("truncated", "done"):
            transition["next", key] = transition["next", key] | mask
            state[key] = state[key] | mask
        return self.env.maybe_reset(state)

    def step(self) -> None:
        """One collected batch per run, its updates, and the evaluations that are due."""
        clock = time.perf_counter()
        batch = self.collect(self.frames_per_batch)
        now = time.perf_counter()
        self.timings["env"], clock = self.timings["env"] + now - clock, now
        for updater, rows in self._rows:
            updater.observe(batch[rows])
        for run in self.runs:
            run.frames += self.frames_per_batch
        now = time.perf_counter()
        self.timings["buffer"], clock = self.timings["buffer"] + now - clock, now
        for updater in self.updaters:
            if updater.updates_per_batch and updater.runs[0].frames >= updater.first_update:
                for run, losses in zip(updater.runs, updater.update(self.safe_point), strict=True):
                    check_finite(run, losses)
                    run.record_losses(losses, updater.updates_per_batch)
        now = time.perf_counter()
        self.timings["update"], clock = self.timings["update"] + now - clock, now
        if any(run.eval_due for run in self.runs):
            self.evaluate()
            self.timings["eval"] += time.perf_counter() - clock

    def evaluate(self) -> None:
        """Every run's evaluation (weights synced first), then tau from the runs' metrics.

        All runs' policies and APT-RL's sources are evaluated together: every episode of every
        policy of one task steps in one vector env, with the episodes each policy would get
        alone (`evaluate_policies`); a fused updater's policies act through one ensemble call
        per step (`_batched_actions`).
        """
        for updater in self.updaters:
            updater.sync()
        by_run: dict[int, dict[int | None, torch.Tensor]] = {}
        measured: dict[int, dict[str, float]] = {}
        for (rows, _), (returns, measures) in zip(
            self.eval_groups, self.evaluate_groups(), strict=True
        ):
            for row, row_returns, lengths in zip(rows, returns, measures.lengths, strict=True):
                run, source = self.evaluated[row]
                by_run.setdefault(id(run), {})[source] = row_returns
                measured.setdefault(id(run), {})[source] = lengths.float().mean().item()
            for (m, _), gap in zip(measures.pairs, measures.gaps().tolist(), strict=True):
                run, source = self.evaluated[rows[m]]
                key = "target" if source is None else "source"
                measured[id(run)][f"action_gap_{key}_states"] = gap
        for run in self.runs:
            mine = by_run[id(run)]
            sources = [mine[i] for i in range(len(run.source_actors))]
            run.evaluate(mine[None], sources or None, measured[id(run)])
        for hook in self.relative_transfer:
            hook.update()
        if self.resume_file is not None:
            clock = time.perf_counter()
            resume.save(self, self.resume_file, self.resume_extra)
            self.timings["resume"] += time.perf_counter() - clock

    def evaluate_groups(self) -> list[tuple[torch.Tensor, EvalMeasures]]:
        """Each task group's deterministic returns [rows, episodes] (`eval_groups`), fused
        updaters acting through their ensemble (`_batched_actions`), with the episodes'
        lengths and where each APT-RL run's target actor and (first) source part, on either
        one's states (`EvalMeasures`)."""
        s = self.runs[0].settings.eval
        out = []
        for rows, env in self.eval_groups:
            policies = [
                self.evaluated[r][0].evaluator.policy_of(self.evaluated[r][1]) for r in rows
            ]
            groups = self._batched_actions(rows)
            index = {
                (id(self.evaluated[r][0]), self.evaluated[r][1]): i for i, r in enumerate(rows)
            }
            pairs = []
            for r in rows:
                run, source = self.evaluated[r]
                if source is None and (id(run), 0) in index:
                    target, first = index[(id(run), None)], index[(id(run), 0)]
                    pairs += [(target, first), (first, target)]
            measures = EvalMeasures(pairs)
            returns = evaluate_policies(
                env, policies, s.episodes, s.seed, s.max_steps, groups, measures
            )
            out.append((returns, measures))
        return out

    def _batched_actions(
        self, rows: Sequence[int] | None = None
    ) -> list[tuple[list[int], BatchedActions]]:
        """(rows, act) for each updater that acts its runs' evaluated policies (targets, or
        APT-RL's sources) in one call (`deterministic_actions`): rows index `rows` (default:
        all of `self.evaluated`)."""
        rows = range(len(self.evaluated)) if rows is None else rows
        row_of = {(id(self.evaluated[r][0]), self.evaluated[r][1]): i for i, r in enumerate(rows)}
        groups = []
        for updater in self.updaters:
            act = getattr(updater, "deterministic_actions", None)
            sources = len(updater.runs[0].source_actors)
            for source in (None, *range(sources)):
                members = [row_of.get((id(run), source)) for run in updater.runs]
                if act is not None and None not in members:
                    groups.append((members, partial(act, source=source)))
        return groups

    def load(self, payload: dict[str, Any]) -> None:
        """Continue from a resume file's payload (`resume.read`)."""
        resume.load(self, payload)

    # -- a whole training -----------------------------------------------------------------
    def start(self) -> None:
        """The frame-0 evaluation (skipped for runs that already have rows)."""
        if any(run.last_row is None for run in self.runs):
            self.evaluate()

    def train(self) -> list[RunResult]:
        """Train to `total_frames` (or a stop request); every run's result.

        Each run's `summary.json` says `running` during training and then `completed`,
        `interrupted` (a signal; `stop_signal` holds it) or `failed` (an exception, a NaN loss:
        then it is raised again after the summaries are written, and no evaluation or
        checkpoint follows the failure).
        """
        clock = time.perf_counter()
        for run in self.runs:
            run.start()
        try:
            self.stop_signal = train_interruptibly(self._loop, self.request_stop, self.stop_now)
        except Exception as error:
            wall = time.perf_counter() - clock
            reason = f"{type(error).__name__}: {error}"
            for run in self.runs:
                run.finish(wall, "failed", reason, self._summary_extra(run))
            self._close()
            self.draw_curves()
            raise
        wall = time.perf_counter() - clock
        if not self.stop_signal:
            return self.finish(wall)
        name = signal.Signals(self.stop_signal).name
        if self.stopping_now:
            return self.finish(wall, "interrupted", f"{name} twice: stopped at once", final=False)
        if self.resume_file is not None:  # a whole batch: resumable from here, not evaluated
            resume.save(self, self.resume_file, self.resume_extra)
        return self.finish(wall, "interrupted", f"{name}: stopped after a batch", final=False)

    def _loop(self) -> None:
        self.start()
        desc = f"{len(self.runs)} run(s)"
        bar = tqdm(total=self.total_frames, disable=not self.progress_bar, desc=desc)
        bar.update(self.frames)
        try:
            while self.frames < self.total_frames and not self.stop_requested:
                before = self.frames
                self.step()
                bar.update(self.frames - before)
                bar.set_postfix_str(self._returns())
        finally:
            bar.close()

    def finish(
        self,
        wall: float,
        status: str = "completed",
        reason: str | None = None,
        final: bool = True,
    ) -> list[RunResult]:
        """A final evaluation (`final`, unless the last batch had one), then each run's
        summary with `status` and `reason`."""
        due = any(run.last_row is None or run.last_row["frames"] < run.frames for run in self.runs)
        if final and due:
            self.evaluate()
        else:
            for updater in self.updaters:
                updater.sync()
        self.draw_curves()  # before the loggers close: they log the figure
        results = [run.finish(wall, status, reason, self._summary_extra(run)) for run in self.runs]
        self._close()
        return results

    def draw_curves(self) -> None:
        """`curves.png` in every run folder (with its tau baseline's curve), and one figure of
        all seeds in the parent folder of `seed<k>` runs. A plotting error only warns."""
        baselines = {id(h.run): h.baseline_rows for h in self.relative_transfer if h.run}
        seeds: dict[Path, list[tuple[int, list]]] = defaultdict(list)
        try:
            for run in self.runs:
                rows = run.rows()
                if not rows:
                    continue
                baseline = baselines.get(id(run))
                title = f"{run.algorithm} on {run.settings.task}, seed {run.seed}"
                plot_run(rows, run.folder / "curves.png", title, baseline and baseline())
                if run.folder.name == seed_folder(run.seed):
                    seeds[run.folder.parent].append((run.seed, rows))
            for parent, runs in seeds.items():
                if len(runs) > 1:
                    title = f"{self.runs[0].algorithm} on {self.runs[0].settings.task}"
                    plot_seeds(runs, parent / "curves.png", f"{title}: {len(runs)} seeds")
        except Exception as error:  # a figure is never worth a run
            warnings.warn(f"curves.png not drawn: {error}", stacklevel=2)

    def _summary_extra(self, run: Run) -> dict[str, Any]:
        """The run's tau summary, and the driver's `timings` (shared by all its runs) as
        `driver_seconds`, where a job's time went."""
        extra: dict[str, Any] = {
            "driver_seconds": {k: round(v, 2) for k, v in self.timings.items()}
        }
        for hook in self.relative_transfer:
            if hook.run is run:
                extra.update(hook.summary())
        return extra

    def _close(self) -> None:
        for env in (self.env, *(env for _, env in self.eval_groups)):
            if not env.is_closed:  # a batched env that never stepped was never started
                env.close()

    def _returns(self) -> str:
        """The runs' last eval returns for the progress bar (APT-RL: also the source's)."""
        rows = [row for row in (run.last_row for run in self.runs) if row]
        text = "eval " + " ".join(f"{r['eval_return']:.0f}" for r in rows)
        sources = [r["source_eval_return"] for r in rows if "source_eval_return" in r]
        if sources:
            text += " | source " + " ".join(f"{v:.0f}" for v in sources)
        return text
