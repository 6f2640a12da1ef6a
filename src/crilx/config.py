"""The config schema and composition outside a Hydra app.

Every key is typed: the root by `RootSchema`, and each option of a config group by its
own schema, which the option's yaml file names first in its defaults list
(`- /schema/<group>/<option>@_here_`). So `seed=abc`, `generator.lambda_gp=abc` and a
misspelt key such as `generator.lamda_gp=3` fail at composition. What types cannot say
(ranges, which components fit a method, writable paths) is checked by `crilx.validate`.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from hydra.core.config_store import ConfigStore
from omegaconf import MISSING, DictConfig, OmegaConf

CONF_DIR = Path(__file__).parent / "conf"


class ConfigError(ValueError):
    """A bad setting; the message is one line naming the field and what is allowed."""


# -- the root ----------------------------------------------------------------------------------


@dataclass
class EnvSchema:
    settle_steps: int = 20
    frame_size: int = 64
    camera: str = "topview"
    shadows: bool = False
    reflections: bool = False
    msaa_samples: int = 0
    goal_marker: bool = False
    object_marker: bool = False
    forward_at_reset: bool = True
    grip: str = "open"


@dataclass
class DataSchema:
    root: str = MISSING
    seed: int = 0
    train_episodes: int = 20
    heldout_episodes: int = 5
    split_seed: int = 0
    workers: int = 2
    dart_noise: float = 0.0
    env: EnvSchema = field(default_factory=EnvSchema)


@dataclass
class TrainSchema:
    # the policy's budget per task: `epochs` passes over the new task's demonstrations, or a fixed number of
    # `steps`; exactly one of them is set (the other null)
    steps: int | None = None
    epochs: float | None = 100.0
    batch_size: int = 64
    lr: float = 1e-3
    lr_schedule: str = "constant"  # a key of crilx.train.lr_schedule.LR_SCHEDULES
    curve_every: int = 100
    channels_last: bool = False
    bf16: bool = False
    weight_average: float = 0.0
    offline_mix: str = "balanced"  # a key of crilx.continual.OFFLINE_MIXES


@dataclass
class BudgetSchema:
    generator_steps: int = 1000
    generator_batch: int = 32
    predictor_steps: int = 1000
    predictor_batch: int = 64
    video_clip: int = 16
    video_span: str = "contiguous"
    gan_width: int = 64
    gan_task_bias: bool = False
    gan_task_bias_modes: int = 1
    predictor_width: int = 64
    predictor_rollout_steps: int = 1
    predictor_anchor: bool = False
    predictor_skips: bool = False
    soft_labels: bool = False
    imagine_end: str = "argmax"
    imagine_leg_cap: bool = False
    predictor_weights: str = "previous"  # a value of crilx.replay.cril.PREDICTOR_WEIGHTS
    scale: float = 1.0
    replay_steps_per: str = "stage"


@dataclass
class EvalSchema:
    episodes: int = 10
    final_episodes: int = 30
    workers: int = 2
    seed: int = 1000
    gifs: bool = True
    stop_threshold: float | None = 0.9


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
    fit_cache: str | None = None
    data: DataSchema = field(default_factory=DataSchema)
    train: TrainSchema = field(default_factory=TrainSchema)
    budget: BudgetSchema = field(default_factory=BudgetSchema)
    eval: EvalSchema = field(default_factory=EvalSchema)
    preset: PresetSchema = field(default_factory=PresetSchema)
    # config groups: each option's own schema (below) types the node; null where a method needs no such part
    policy: Any = None
    replay: Any = None
    generator: Any = None
    predictor: Any = None
    task_sequence: Any = None
    logger: Any = None
    method: Any = None


# -- the options of the config groups: one schema per option, all values from the option's yaml ---


@dataclass
class AugmentSchema:
    erasing_p: float = MISSING
    erasing_scale: list[float] = MISSING
    jitter: float = MISSING
    noise_std: float = MISSING
    blur_p: float = MISSING
    blur_sigma: list[float] = MISSING
    shift: int = 0


@dataclass
class CNNPolicySchema:
    name: str = MISSING
    channels: list[int] = MISSING
    kernels: list[int] = MISSING
    hidden: list[int] = MISSING
    augment: AugmentSchema = field(default_factory=AugmentSchema)


@dataclass
class KeypointPolicySchema(CNNPolicySchema):  # the CNN's fields, and its encoder's own
    strides: list[int] = MISSING
    keypoints: int = MISSING


@dataclass
class ReplaySchema:
    """A strategy without settings of its own (finetune, rehearsal, joint, tdgr)."""

    name: str = MISSING


@dataclass
class TDGRReplaySchema(ReplaySchema):
    soft_labels: bool = False  # label replayed frames with the previous policy's distribution (distillation)


@dataclass
class DGRReplaySchema(ReplaySchema):
    sample_factor: int | None = MISSING  # null: the framework's parity rule (see crilx.replay.dgr)
    soft_labels: bool = False  # label replayed frames with the previous policy's distribution (distillation)


@dataclass
class CRILReplaySchema(ReplaySchema):
    length_margin: float = MISSING
    imagine_end: str = MISSING  # a key of crilx.replay.cril.IMAGINATION_ENDS
    episode_factor: int = 1  # imagined trajectories per earlier task: k x the new task's demonstrations
    soft_labels: bool = False  # label imagined frames with the previous policy's distribution (distillation)
    labeller: str = "previous"  # a value of crilx.replay.cril.LABELLERS: who imagines and labels an earlier task
    leg_cap: bool = False  # no imagined leg longer than the task's longest real one of that move
    predictor_data: str = "mixed"  # a key of crilx.replay.cril.PREDICTOR_DATA: what the predictor learns from
    predictor_depth: int = 20  # with predictor_data=early: the imagined frames a trajectory the predictor learns from
    predictor_weights: str = "previous"  # a value of crilx.replay.cril.PREDICTOR_WEIGHTS: whose next frames an earlier
    # task's imagined trajectories are drawn with


@dataclass
class FitSchema:
    """What every trained component has: its registered name and its training budget."""

    name: str = MISSING
    steps: int = MISSING
    batch_size: int = MISSING


@dataclass
class WGANGPSchema(FitSchema):
    z_dim: int = MISSING
    base_channels: int = MISSING
    lambda_gp: float = MISSING
    n_critic: int = MISSING
    gp_samples: int | None = None
    lr: float = MISSING
    betas: list[float] = MISSING
    critic_norm: str = MISSING
    conditioning: str = MISSING
    batch_std: str = "none"
    ema_decay: float = MISSING
    augment: list[str] = field(default_factory=list)
    task_bias: bool = False
    task_bias_modes: int = 1


@dataclass
class VAESchema(FitSchema):
    z_dim: int = MISSING
    base_channels: int = MISSING
    beta: float = MISSING
    lr: float = MISSING


@dataclass
class MoCoGANSchema(FitSchema):
    gen_base: int = MISSING
    critic_base: int = MISSING
    clip_len: int = MISSING
    lr: float = MISSING
    betas: list[float] = MISSING
    n_critic: int = MISSING
    gp_lambda: float = MISSING
    ema_decay: float = MISSING
    task_bias: bool = False
    task_bias_modes: int = 1
    clip_span: str = "contiguous"
    task_bias_phases: bool | None = None


@dataclass
class EncDecSchema(FitSchema):
    base_channels: int = MISSING
    code_dim: int = MISSING
    embed_dim: int = MISSING
    residual: bool = MISSING
    lr: float = MISSING
    input_noise: float = 0.0
    rollout_steps: int = 1
    anchor: bool = False
    anchor_mask_weight: float = 0.0
    skips: bool = False
    motion_weight: float = 0.0
    gdl_weight: float = 0.0
    from_first: bool = False
    net_move: bool = False
    weight_average: float = 0.0


@dataclass
class TaskSequenceSchema:
    name: str = MISSING
    tasks: list[str] = MISSING
    limit: int | None = MISSING


@dataclass
class LoggerSchema:
    name: str = MISSING


@dataclass
class WandbLoggerSchema(LoggerSchema):
    project: str = MISSING
    entity: str | None = MISSING
    mode: str = MISSING
    dir: str | None = MISSING


@dataclass
class MethodSchema:
    name: str = MISSING


# config group -> option (the yaml file's stem) -> its schema, stored as /schema/<group>/<option>
GROUP_SCHEMAS: dict[str, dict[str, type]] = {
    "policy": {"cnn": CNNPolicySchema, "coordconv": CNNPolicySchema, "keypoints": KeypointPolicySchema},
    "replay": {"finetune": ReplaySchema, "rehearsal": ReplaySchema, "joint": ReplaySchema, "tdgr": TDGRReplaySchema,
               "dgr": DGRReplaySchema, "cril": CRILReplaySchema},
    "generator": {"wgangp": WGANGPSchema, "vae": VAESchema, "mocogan": MoCoGANSchema,
                  "mocogan_whole": MoCoGANSchema},
    "predictor": {"encdec": EncDecSchema, "unet": EncDecSchema},
    "task_sequence": {"metaworld10": TaskSequenceSchema, "synthetic": TaskSequenceSchema,
                      "imported": TaskSequenceSchema},
    "logger": {"none": LoggerSchema, "wandb": WandbLoggerSchema},
    "method": {m: MethodSchema for m in ("finetune", "rehearsal", "joint", "dgr", "tdgr", "cril", "cril_vae")},
}


def _store_schemas() -> None:
    cs = ConfigStore.instance()
    cs.store(name="crilx_schema", node=RootSchema)
    for group, options in GROUP_SCHEMAS.items():
        for option, node in options.items():
            cs.store(group=f"schema/{group}", name=option, node=node)


_store_schemas()


def scaled(budget: float, scale: float) -> int:
    """A step budget times `budget.scale`, at least 1: the paper preset's budgets shrunk for a CPU check, its
    widths, batches and data kept (`${scaled:800,${budget.scale}}` in conf/preset/paper.yaml)."""
    return max(1, int(round(float(budget) * float(scale))))


if not OmegaConf.has_resolver("scaled"):
    OmegaConf.register_new_resolver("scaled", scaled)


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
