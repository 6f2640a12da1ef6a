"""Run logging: a local metrics.jsonl always, and Weights & Biases on top when `logger=wandb`.

W&B runs offline by default (nothing leaves the machine) and is grouped by sweep
and method and tagged with the seed, so a dashboard of a sweep needs no set-up.
"""

from __future__ import annotations

import json
import os
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

from omegaconf import DictConfig, OmegaConf

from crilx.registry import Registry


class RunLogger:
    """Appends one JSON object per event to metrics.jsonl; subclasses mirror events elsewhere."""

    def __init__(self, run_dir: Path, cfg: DictConfig | None = None, resume_id: str | None = None) -> None:
        """`cfg` and `resume_id` are for loggers that mirror a run elsewhere; a local log needs neither."""
        self.path = Path(run_dir) / "metrics.jsonl"
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self._f = open(self.path, "a", buffering=1)

    def log(self, record: dict[str, Any]) -> None:
        self._f.write(json.dumps({"time": round(time.time(), 3), **record}) + "\n")

    def image(self, key: str, path: Path, step: int | None = None) -> None:
        self.log({"event": "image", "key": key, "path": str(path)})

    def video(self, key: str, path: Path, step: int | None = None) -> None:
        self.log({"event": "video", "key": key, "path": str(path)})

    def summary(self, values: dict[str, Any]) -> None:
        self.log({"event": "summary", **values})

    def finish(self) -> None:
        if not self._f.closed:
            self._f.close()


LOGGERS: Registry[Callable[..., RunLogger]] = Registry("logger")
LOGGERS.register("none")(RunLogger)


@LOGGERS.register("wandb")
class WandbLogger(RunLogger):
    def __init__(
        self,
        run_dir: Path,
        cfg: DictConfig,
        project: str = "crilx",
        entity: str | None = None,
        mode: str = "offline",
        dir: str | None = None,
        resume_id: str | None = None,
    ) -> None:
        super().__init__(run_dir)
        import wandb

        os.environ.setdefault("WANDB_SILENT", "true")
        self._wandb = wandb
        method = cfg.method.name
        self.run = wandb.init(
            project=project,
            entity=entity,
            mode=mode,
            dir=str(dir or run_dir),
            group=f"{cfg.sweep}/{method}",
            job_type=method,
            name=f"{method}-seed{cfg.seed}",
            tags=[f"seed={cfg.seed}", method, cfg.preset.name],
            config=OmegaConf.to_container(cfg, resolve=True),  # type: ignore[arg-type]
            id=resume_id,
            resume="allow" if resume_id else None,
            reinit="finish_previous",
        )

    def log(self, record: dict[str, Any]) -> None:
        super().log(record)
        numbers = {k: v for k, v in record.items() if isinstance(v, (int, float)) and not isinstance(v, bool)}
        if numbers:
            self.run.log(numbers)

    def image(self, key: str, path: Path, step: int | None = None) -> None:
        super().image(key, path)
        self.run.log({key: self._wandb.Image(str(path))})

    def video(self, key: str, path: Path, step: int | None = None) -> None:
        super().video(key, path)
        self.run.log({key: self._wandb.Video(str(path), format="gif")})

    def summary(self, values: dict[str, Any]) -> None:
        super().summary(values)
        for k, v in values.items():
            self.run.summary[k] = v

    def finish(self) -> None:
        try:
            self.run.finish()
        finally:
            super().finish()


def build_logger(cfg: DictConfig, run_dir: Path, resume_id: str | None = None) -> RunLogger:
    """`resume_id` continues the W&B run of an interrupted run instead of starting a second one."""
    opts = {k: v for k, v in cfg.logger.items() if k != "name"}
    return LOGGERS.build(cfg.logger.name, run_dir=run_dir, cfg=cfg, resume_id=resume_id, **opts)
