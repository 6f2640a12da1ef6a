"""The config schema, composition outside a Hydra app, and the one up-front validation of a resolved config.

The schema types the root keys so that `seed=abc` fails at composition; `validate`
checks what types cannot (ranges, names in registries, writable paths) before any
work starts, and every problem is one line naming the field and what is allowed.
"""

from __future__ import annotations

import tempfile
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from hydra.core.config_store import ConfigStore
from omegaconf import MISSING, DictConfig, OmegaConf

CONF_DIR = Path(__file__).parent / "conf"
DEVICES = ("auto", "cpu", "cuda")


class ConfigError(ValueError):
    """A bad setting; the message is one line naming the field and what is allowed."""


@dataclass
class EnvSchema:
    settle_steps: int = 20
    frame_size: int = 64
    camera: str = "topview"
    shadows: bool = False
    reflections: bool = False
    msaa_samples: int = 0


@dataclass
class DataSchema:
    root: str = MISSING
    seed: int = 0
    train_episodes: int = 20
    heldout_episodes: int = 5
    split_seed: int = 0
    workers: int = 2
    env: EnvSchema = field(default_factory=EnvSchema)


@dataclass
class TrainSchema:
    steps: int = 1500
    batch_size: int = 64
    lr: float = 1e-3
    curve_every: int = 100


@dataclass
class BudgetSchema:
    generator_steps: int = 1000
    generator_batch: int = 32
    predictor_steps: int = 1000
    predictor_batch: int = 64
    video_clip: int = 16
    gan_width: int = 64
    predictor_width: int = 64


@dataclass
class EvalSchema:
    episodes: int = 10
    final_episodes: int = 30
    workers: int = 2
    seed: int = 1000
    gifs: bool = True


@dataclass
class PresetSchema:
    name: str = MISSING


@dataclass
class RootSchema:
    seed: int = 0
    device: str = "auto"
    threads: int = 0
    sweep: str = MISSING
    out_root: str = "multirun"
    progress: bool = True
    data: DataSchema = field(default_factory=DataSchema)
    train: TrainSchema = field(default_factory=TrainSchema)
    budget: BudgetSchema = field(default_factory=BudgetSchema)
    eval: EvalSchema = field(default_factory=EvalSchema)
    preset: PresetSchema = field(default_factory=PresetSchema)
    # component groups: free-form, each checked against its registry by `validate`
    policy: Any = None
    replay: Any = None
    generator: Any = None
    predictor: Any = None
    task_sequence: Any = None
    logger: Any = None
    method: Any = None


ConfigStore.instance().store(name="crilx_schema", node=RootSchema)


def compose_config(overrides: list[str] | tuple[str, ...] = ()) -> DictConfig:
    """The training config as `crilx` would see it, for tools and tests (Hydra's compose API)."""
    from hydra import compose, initialize_config_dir
    from hydra.core.global_hydra import GlobalHydra

    GlobalHydra.instance().clear()
    try:
        with initialize_config_dir(config_dir=str(CONF_DIR), version_base="1.3"):
            return compose(config_name="config", overrides=list(overrides), return_hydra_config=False)
    finally:
        GlobalHydra.instance().clear()


def group_options(group: str) -> list[str]:
    return sorted(p.stem for p in (CONF_DIR / group).glob("*.yaml"))


def tasks_of(cfg: DictConfig) -> list[str]:
    """The task sequence after the preset's `limit`."""
    tasks = list(cfg.task_sequence.tasks)
    limit = cfg.task_sequence.get("limit")
    return tasks[:limit] if limit else tasks


def _positive(cfg: DictConfig, key: str, allow_zero: bool = False) -> None:
    value = OmegaConf.select(cfg, key)
    if value is None or value < 0 or (value == 0 and not allow_zero):
        allowed = ">= 0" if allow_zero else "> 0"
        raise ConfigError(f"{key}={value} is invalid; allowed: a number {allowed}")


def validate(cfg: DictConfig) -> None:
    """Raise ConfigError on the first bad setting; called once before a run does any work."""
    from crilx.components import check_components

    if cfg.get("method") is None:
        raise ConfigError(f"no method chosen; use +method=NAME with NAME in: {', '.join(group_options('method'))}")
    if cfg.device not in DEVICES:
        raise ConfigError(f"device={cfg.device} is invalid; allowed: {', '.join(DEVICES)}")
    if cfg.device == "cuda":
        import torch

        if not torch.cuda.is_available():
            raise ConfigError("device=cuda but no CUDA device is available; allowed here: auto, cpu")
    for key in ("data.train_episodes", "train.steps", "train.batch_size", "train.lr", "train.curve_every"):
        _positive(cfg, key)
    for key in ("data.heldout_episodes", "eval.episodes", "eval.final_episodes", "threads", "data.workers", "eval.workers",
                "data.env.settle_steps", "data.env.msaa_samples") + tuple(
        f"budget.{k}" for k in cfg.budget
    ):
        _positive(cfg, key, allow_zero=True)
    if cfg.data.env.frame_size != 64:
        raise ConfigError(f"data.env.frame_size={cfg.data.env.frame_size} is invalid; allowed: 64 (the models' input size)")
    if cfg.data.heldout_episodes < 1:
        raise ConfigError("data.heldout_episodes=0 is invalid; allowed: >= 1 (held-out accuracy needs them)")
    if cfg.data.heldout_episodes > cfg.data.train_episodes:
        raise ConfigError(
            f"data.heldout_episodes={cfg.data.heldout_episodes} is more than data.train_episodes="
            f"{cfg.data.train_episodes}; allowed: 1 .. data.train_episodes"
        )
    if cfg.logger.get("mode") is not None and cfg.logger.mode not in ("offline", "online", "disabled"):
        raise ConfigError(f"logger.mode={cfg.logger.mode} is invalid; allowed: offline, online, disabled")
    limit = cfg.task_sequence.get("limit")
    if limit is not None and limit < 1:
        raise ConfigError(f"task_sequence.limit={limit} is invalid; allowed: null or >= 1")
    if not tasks_of(cfg):
        raise ConfigError("task_sequence.tasks is empty; list at least one task")
    check_components(cfg)
    _writable(cfg.out_root, "out_root")


def _writable(path: str, key: str) -> None:
    """Create the directory and write a probe file in it: permission bits alone miss read-only mounts."""
    p = Path(path).expanduser().absolute()
    try:
        p.mkdir(parents=True, exist_ok=True)
        with tempfile.NamedTemporaryFile(dir=p, prefix=".crilx-probe-"):
            pass
    except OSError as e:
        raise ConfigError(f"{key}={path} is not writable ({e.strerror}); allowed: a directory you can write to") from None
