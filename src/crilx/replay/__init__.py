"""Replay strategies, one module per `conf/replay/NAME.yaml`; importing this package registers them all."""

import importlib
import pkgutil

from crilx.replay.base import REPLAYS, ReplayStrategy, StageContext, build_replay

for _m in pkgutil.iter_modules(__path__):
    if _m.name != "base":
        importlib.import_module(f"{__name__}.{_m.name}")

__all__ = ["REPLAYS", "ReplayStrategy", "StageContext", "build_replay"]
