"""Every registry in one place: what each config group may name, and which role each name fills."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from crilx.models.registry import ROLES, Role
from crilx.registry import Registry, UnknownComponentError


class GroupRegistry:
    """The names of one config group, gathered from the registries of the roles that group picks.

    Each name belongs to exactly one role: `generator=wgangp` is a frame generator, `generator=mocogan`
    a trajectory generator, and a replay strategy's `needs` say which of them it can use.
    """

    def __init__(self, group: str, roles: tuple[Role, ...]) -> None:
        self.group = group
        self.roles = roles

    def role_of(self, name: str) -> Role:
        found = [r for r in self.roles if name in r.registry]
        if not found:
            raise UnknownComponentError(f"unknown {self.group} '{name}'; known: {', '.join(self.names())}")
        if len(found) > 1:
            raise ValueError(f"{self.group} '{name}' is registered as {' and as '.join(r.title for r in found)}")
        return found[0]

    def get(self, name: str) -> Callable[..., Any]:
        return self.role_of(name).registry.get(name)

    def names(self) -> list[str]:
        return sorted(n for r in self.roles for n in r.registry.names())

    def __contains__(self, name: object) -> bool:
        return any(name in r.registry for r in self.roles)


def role_groups() -> dict[str, GroupRegistry]:
    """The config groups that pick a role's model (generator, predictor), each over its roles."""
    import crilx.models  # noqa: F401  (importing the models fills the role registries)

    groups = dict.fromkeys(r.group for r in ROLES)
    return {g: GroupRegistry(g, tuple(r for r in ROLES if r.group == g)) for g in groups}


def registries() -> dict[str, Registry | GroupRegistry]:
    """Config group -> what its `name` (or the sequence's source) is looked up in."""
    from crilx.loggers import LOGGERS
    from crilx.models.policy import POLICIES
    from crilx.replay import REPLAYS
    from crilx.sources import SOURCES

    return {
        "policy": POLICIES,
        "replay": REPLAYS,
        **role_groups(),
        "task_sequence": SOURCES,
        "logger": LOGGERS,
    }
