"""Where a task sequence's demonstrations and environments come from, selected by `task_sequence.name`.

metaworld: collected with the scripted experts (once, then cached in the store);
imported: brought in with `crilx-data import` (no simulator, so no closed-loop success);
synthetic: drawn in code, for tests and quick checks of the loop.

Beside the Meta-World source stand the helpers that turn a config into the collection specs
it asks for, so the training run and `crilx-data collect` ask for the very same data.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from typing import TYPE_CHECKING, Any, Protocol

from omegaconf import DictConfig, OmegaConf

from crilx.config import tasks_of
from crilx.registry import Registry
from crilx.trajectories import Trajectories

if TYPE_CHECKING:
    from crilx.data.store import DemoSpec
    from crilx.sim.env import EnvSettings


class TaskSource(Protocol):
    def known_tasks(self, cfg: DictConfig) -> list[str]: ...

    def demonstrations(self, cfg: DictConfig, tasks: list[str]) -> list[Trajectories]:
        """Per task, train + held-out episodes (the stream splits them)."""
        ...

    def make_env(self, cfg: DictConfig, task: str) -> Any | None:
        """An env with reset(seed) -> frame and step(action) -> (frame, success); None if there is no simulator."""
        ...

    def make_expert(self, task: str) -> Any | None: ...

    def step_cap(self, task: str) -> int: ...


SOURCES: Registry[Callable[[], TaskSource]] = Registry("task_sequence")


@SOURCES.register("metaworld")
class MetaWorldSource:
    def known_tasks(self, cfg: DictConfig) -> list[str]:
        from crilx.experts import known_tasks

        return known_tasks()

    def demonstrations(self, cfg: DictConfig, tasks: list[str]) -> list[Trajectories]:
        from crilx.data.collect import collect
        from crilx.data.store import DemoStore

        specs = [spec_for_task(str(t), cfg) for t in tasks]  # only the tasks asked for
        store = DemoStore(cfg.data.root)
        out = collect(specs, store, workers=cfg.data.workers, progress=cfg.progress)
        return [out[t] for t in tasks]

    def make_env(self, cfg: DictConfig, task: str) -> Any:
        from crilx.sim.env import DiscreteEnv, EnvSettings

        return DiscreteEnv(task, EnvSettings(**cfg.data.env))

    def make_expert(self, task: str) -> Any:
        from crilx.experts import make_expert

        return make_expert(task)

    def step_cap(self, task: str) -> int:
        from crilx.experts import step_cap

        return step_cap(task)


def env_settings_from(cfg_env: Mapping[str, Any] | None) -> EnvSettings:
    """The renderer settings of `data.env` (all of them part of the data's cache key)."""
    from crilx.sim.env import EnvSettings

    if cfg_env is None:
        return EnvSettings()
    d = OmegaConf.to_container(cfg_env, resolve=True) if isinstance(cfg_env, DictConfig) else dict(cfg_env)
    try:
        return EnvSettings(**d)
    except TypeError:
        known = ", ".join(EnvSettings.__dataclass_fields__)
        raise ValueError(f"data.env holds unknown settings {sorted(d)}; known: {known}") from None


def spec_for_task(task: str, cfg: Any) -> DemoSpec:
    """The spec of one task under the config's `data` section (train + held-out episodes)."""
    from crilx.data.store import DemoSpec
    from crilx.experts import make_expert

    data = cfg.data
    return DemoSpec(
        task=task,
        episodes=int(data.train_episodes) + int(data.heldout_episodes),
        seed=int(data.seed),
        env=env_settings_from(data.get("env")),
        expert_version=str(make_expert(task).version),
        dart_noise=float(data.get("dart_noise", 0.0)),
    )


def specs_from_config(cfg: Any) -> list[DemoSpec]:
    """The specs of the configured task sequence (after the preset's limit), in sequence order."""
    return [spec_for_task(str(t), cfg) for t in tasks_of(cfg)]


@SOURCES.register("imported")
class ImportedSource:
    def known_tasks(self, cfg: DictConfig) -> list[str]:
        from crilx.data.store import DemoStore

        return DemoStore(cfg.data.root).imported_tasks()

    def demonstrations(self, cfg: DictConfig, tasks: list[str]) -> list[Trajectories]:
        from crilx.data.store import DemoStore

        store = DemoStore(cfg.data.root)
        return [store.load_imported(t) for t in tasks]

    def make_env(self, cfg: DictConfig, task: str) -> None:
        return None

    def make_expert(self, task: str) -> None:
        return None

    def step_cap(self, task: str) -> int:
        return 124


@SOURCES.register("synthetic")
class SyntheticSource:
    def known_tasks(self, cfg: DictConfig) -> list[str]:
        from crilx.synthetic import TASKS

        return list(TASKS)

    def demonstrations(self, cfg: DictConfig, tasks: list[str]) -> list[Trajectories]:
        from crilx.synthetic import demonstrations

        n = cfg.data.train_episodes + cfg.data.heldout_episodes
        return [demonstrations(t, n, cfg.data.seed) for t in tasks]

    def make_env(self, cfg: DictConfig, task: str) -> Any:
        from crilx.synthetic import SyntheticEnv

        return SyntheticEnv(task)

    def make_expert(self, task: str) -> Any:
        from crilx.synthetic import SyntheticExpert

        return SyntheticExpert()

    def step_cap(self, task: str) -> int:
        return 64


def source_of(cfg: DictConfig) -> TaskSource:
    return SOURCES.build(cfg.task_sequence.name)
