"""Every registry in one place: what each config group may name, checked before a run starts."""

from __future__ import annotations

from omegaconf import DictConfig

from crilx.registry import Registry


def registries() -> dict[str, Registry]:
    """Config group -> the registry its `name` (or the sequence's source) is looked up in."""
    from crilx.loggers import LOGGERS
    from crilx.models.policy import POLICIES
    from crilx.models.registry import GENERATORS, PREDICTORS
    from crilx.replay import REPLAYS
    from crilx.sources import SOURCES

    return {
        "policy": POLICIES,
        "replay": REPLAYS,
        "generator": GENERATORS,
        "predictor": PREDICTORS,
        "task_sequence": SOURCES,
        "logger": LOGGERS,
    }


def check_components(cfg: DictConfig) -> None:
    """Each chosen component exists, and every task of the sequence is known to its source."""
    from crilx.config import ConfigError, tasks_of
    from crilx.registry import UnknownComponentError
    from crilx.sources import source_of

    for group, registry in registries().items():
        node = cfg.get(group)
        if node is None:
            continue
        try:
            registry.get(node.name)
        except UnknownComponentError as e:
            raise ConfigError(f"{group}.name: {e}") from None
    known = source_of(cfg).known_tasks(cfg)
    for task in tasks_of(cfg):
        if task not in known:
            raise ConfigError(
                f"task_sequence.tasks: unknown task '{task}'; known: {', '.join(known) or '(none imported yet)'}"
            )
