"""The one up-front check of a resolved config, called before a run (or a sweep) does any work.

Types are checked at composition (`crilx.config`); this checks what they cannot: ranges, keys
added with `+` that no schema knows, writable paths, names in registries, whether the chosen
components fill the roles the method's replay strategy declares it needs, and the tasks.
Every problem is one `ConfigError` line naming the setting and what is allowed.
"""

from __future__ import annotations

import dataclasses
import shutil
import tempfile
from pathlib import Path

from omegaconf import DictConfig, OmegaConf

from crilx.components import registries, role_groups
from crilx.config import ConfigError, group_options, tasks_of

DEVICES = ("auto", "cpu", "cuda")


def validate(cfg: DictConfig) -> None:
    """Raise ConfigError on the first bad setting."""
    if cfg.get("method") is None:
        raise ConfigError(f"no method chosen; use +method=NAME with NAME in: {', '.join(group_options('method'))}")
    check_settings(cfg)
    check_keys(cfg)
    check_paths(cfg)
    check_components(cfg)
    check_tasks(cfg)


# -- values -----------------------------------------------------------------------------------


def _positive(cfg: DictConfig, key: str, allow_zero: bool = False) -> None:
    value = OmegaConf.select(cfg, key)
    if value is None or value < 0 or (value == 0 and not allow_zero):
        allowed = ">= 0" if allow_zero else "> 0"
        raise ConfigError(f"{key}={value} is invalid; allowed: a number {allowed}")


def check_settings(cfg: DictConfig) -> None:
    if cfg.device not in DEVICES:
        raise ConfigError(f"device={cfg.device} is invalid; allowed: {', '.join(DEVICES)}")
    if cfg.device == "cuda":
        import torch

        if not torch.cuda.is_available():
            raise ConfigError("device=cuda but no CUDA device is available; allowed here: auto, cpu")
    for key in ("data.train_episodes", "train.batch_size", "train.lr", "train.curve_every"):
        _positive(cfg, key)
    given = [k for k in ("steps", "epochs") if cfg.train.get(k) is not None]
    for key in given:
        _positive(cfg, f"train.{key}")
    if len(given) != 1:
        raise ConfigError(f"train.steps={cfg.train.steps} with train.epochs={cfg.train.epochs} is invalid; allowed: "
                          "exactly one set, e.g. train.steps=N train.epochs=null or train.epochs=E train.steps=null")
    for key in ("data.heldout_episodes", "eval.episodes", "eval.final_episodes", "threads", "data.workers", "eval.workers",
                "data.env.settle_steps", "data.env.msaa_samples") + tuple(
        f"budget.{k}" for k in cfg.budget if not isinstance(cfg.budget[k], str)
    ):
        _positive(cfg, key, allow_zero=True)
    from crilx.sim import grip

    try:
        grip.check(cfg.data.env.get("grip", "open"))
    except ValueError as e:
        raise ConfigError(str(e)) from None
    noise = cfg.data.get("dart_noise", 0.0)
    if noise is None or not 0.0 <= noise < 1.0:
        raise ConfigError(f"data.dart_noise={noise} is invalid; allowed: a probability in [0, 1) (0: clean demonstrations)")
    average = cfg.train.get("weight_average", 0.0)
    if average is None or not 0.0 <= average < 1.0:
        raise ConfigError(f"train.weight_average={average} is invalid; allowed: a decay in [0, 1) (0: off)")
    if not cfg.budget.scale > 0:
        raise ConfigError(f"budget.scale={cfg.budget.scale} is invalid; allowed: a number > 0 (1: the preset's budgets)")
    from crilx.replay.cril import IMAGINATION_ENDS, LABELLERS, PREDICTOR_DATA, PREDICTOR_WEIGHTS
    from crilx.replay.generative import STEP_RULES

    if cfg.budget.replay_steps_per not in STEP_RULES:
        raise ConfigError(f"budget.replay_steps_per={cfg.budget.replay_steps_per} is unknown; allowed: "
                          f"{', '.join(STEP_RULES)}")

    from crilx.continual import OFFLINE_MIXES
    from crilx.train.lr_schedule import LR_SCHEDULES

    if cfg.train.get("lr_schedule", "constant") not in LR_SCHEDULES:
        raise ConfigError(f"train.lr_schedule={cfg.train.lr_schedule} is unknown; allowed: {', '.join(LR_SCHEDULES)}")

    if cfg.train.get("offline_mix", "balanced") not in OFFLINE_MIXES:
        raise ConfigError(f"train.offline_mix={cfg.train.offline_mix} is unknown; allowed: {', '.join(OFFLINE_MIXES)}")
    if cfg.budget.imagine_end not in IMAGINATION_ENDS:
        raise ConfigError(f"budget.imagine_end={cfg.budget.imagine_end} is unknown; allowed: "
                          f"{', '.join(IMAGINATION_ENDS)}")
    from crilx.models.mocogan import CLIP_SPANS

    generator = cfg.get("generator") or {}
    for key, span in (("budget.video_span", cfg.budget.get("video_span")), ("generator.clip_span",
                                                                           generator.get("clip_span"))):
        if span is not None and span not in CLIP_SPANS:
            raise ConfigError(f"{key}={span} is unknown; allowed: {', '.join(CLIP_SPANS)}")
    if generator.get("task_bias_phases") and not (generator.get("task_bias") and generator.get("clip_span") == "whole"):
        raise ConfigError("generator.task_bias_phases=true is invalid here; allowed: with generator.task_bias=true "
                          "and whole clips (budget.video_span=whole or generator=mocogan_whole), else null or false")
    if cfg.train.bf16:
        import torch

        from crilx.train.policy_trainer import native_bf16

        device = cfg.device if cfg.device != "auto" else ("cuda" if torch.cuda.is_available() else "cpu")
        if not native_bf16(device):
            raise ConfigError("train.bf16=true is invalid here: this machine has no native bf16 (AMX, AVX-512 BF16 "
                              "or a bf16 GPU), where autocast is slower than fp32; allowed: train.bf16=false")
    for key, modes, bias in (("budget.gan_task_bias", cfg.budget.get("gan_task_bias_modes"), cfg.budget.gan_task_bias),
                             ("generator.task_bias", generator.get("task_bias_modes"), generator.get("task_bias"))):
        if modes is not None and (modes < 1 or (modes > 1 and not bias)):
            raise ConfigError(f"{key}_modes={modes} is invalid; allowed: 1, or K > 1 with {key}=true "
                              "(K bias images a task)")
    pred = cfg.get("predictor") or {}
    for key in ("input_noise", "motion_weight", "gdl_weight", "anchor_mask_weight"):
        if pred.get(key) is not None:
            _positive(cfg, f"predictor.{key}", allow_zero=True)
    if pred.get("anchor_mask_weight") and not pred.get("anchor"):
        raise ConfigError(f"predictor.anchor_mask_weight={pred.get('anchor_mask_weight')} is invalid without the "
                          "anchor; allowed: 0, or a weight > 0 with budget.predictor_anchor=true")
    if pred.get("net_move") and pred.get("from_first"):
        raise ConfigError("predictor.net_move=true is invalid with predictor.from_first=true, which already reads the "
                          "net move; allowed: one of them")
    average = pred.get("weight_average")
    if average is not None and not 0.0 <= average < 1.0:
        raise ConfigError(f"predictor.weight_average={average} is invalid; allowed: a decay in [0, 1) (0: off)")
    factor = (cfg.get("replay") or {}).get("episode_factor")
    if factor is not None and not (isinstance(factor, int) and factor >= 1):
        raise ConfigError(f"replay.episode_factor={factor} is invalid; allowed: a whole number >= 1 (1: as many "
                          "imagined trajectories per earlier task as the new task has demonstrations)")
    weights = (cfg.get("budget") or {}).get("predictor_weights")
    if weights is not None and weights not in PREDICTOR_WEIGHTS:
        raise ConfigError(f"budget.predictor_weights={weights} is unknown; allowed: {', '.join(PREDICTOR_WEIGHTS)}")
    labeller = (cfg.get("replay") or {}).get("labeller")
    if labeller is not None and labeller not in LABELLERS:
        raise ConfigError(f"replay.labeller={labeller} is unknown; allowed: {', '.join(LABELLERS)}")
    weights = (cfg.get("replay") or {}).get("predictor_weights")
    if weights is not None and weights not in PREDICTOR_WEIGHTS:
        raise ConfigError(f"replay.predictor_weights={weights} is unknown; allowed: {', '.join(PREDICTOR_WEIGHTS)}")
    seen = (cfg.get("replay") or {}).get("predictor_data")
    if seen is not None and seen not in PREDICTOR_DATA:
        raise ConfigError(f"replay.predictor_data={seen} is unknown; allowed: {', '.join(PREDICTOR_DATA)}")
    depth = (cfg.get("replay") or {}).get("predictor_depth")
    if depth is not None and not (isinstance(depth, int) and depth >= 2):
        raise ConfigError(f"replay.predictor_depth={depth} is invalid; allowed: a whole number >= 2 (the imagined "
                          "frames a trajectory the predictor learns from with predictor_data=early)")
    tau = cfg.eval.get("stop_threshold")
    if tau is not None and not 0.0 < tau <= 1.0:
        raise ConfigError(f"eval.stop_threshold={tau} is invalid; allowed: a probability in (0, 1], or null (argmax)")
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


def check_keys(cfg: DictConfig, path: str = "") -> None:
    """Every key is a field of its node's schema: `+generator.lamda_gp=3` gets past composition, not past this."""
    schema = OmegaConf.get_type(cfg)
    if dataclasses.is_dataclass(schema):
        known = [f.name for f in dataclasses.fields(schema)]
        for key in cfg:
            if key not in known:
                where = path.rstrip(".") or "the config"
                where += f" '{cfg.name}'" if path and "name" in cfg else ""
                raise ConfigError(f"{path}{key} is not a setting of {where}; known: {', '.join(known)}")
    for key in cfg:
        if not OmegaConf.is_interpolation(cfg, str(key)) and isinstance(cfg[key], DictConfig):
            check_keys(cfg[key], f"{path}{key}.")


# -- paths ------------------------------------------------------------------------------------


def check_paths(cfg: DictConfig) -> None:
    _writable(cfg.out_root, "out_root")
    _creatable(cfg.data.root, "data.root")
    if cfg.get("fit_cache"):
        _creatable(cfg.fit_cache, "fit_cache")


def _not_writable(path: str, key: str, e: OSError) -> ConfigError:
    return ConfigError(f"{key}={path} is not writable ({e.strerror or e}); allowed: a directory you can write to")


def _writable(path: str, key: str) -> None:
    """Create the directory and write a probe file in it: permission bits alone miss read-only mounts."""
    p = Path(path).expanduser().absolute()
    try:
        p.mkdir(parents=True, exist_ok=True)
        with tempfile.NamedTemporaryFile(dir=p, prefix=".crilx-probe-"):
            pass
    except OSError as e:
        raise _not_writable(path, key, e) from None


def _creatable(path: str, key: str) -> None:
    """The directory exists and takes a new entry, or its nearest existing parent does; nothing is left behind."""
    p = Path(path).expanduser().absolute()
    try:
        probe = p
        while not probe.exists():
            probe = probe.parent
        if not probe.is_dir():
            raise NotADirectoryError(20, "Not a directory", str(probe))
        shutil.rmtree(tempfile.mkdtemp(dir=probe, prefix=".crilx-probe-"))
    except OSError as e:
        raise _not_writable(path, key, e) from None


# -- components -------------------------------------------------------------------------------


def check_components(cfg: DictConfig) -> None:
    """Each chosen name is registered, and the generator and predictor fill the roles the strategy needs."""
    from crilx.registry import UnknownComponentError

    for group, registry in registries().items():
        node = cfg.get(group)
        if node is None:
            continue
        try:
            registry.get(node.name)
        except UnknownComponentError as e:
            raise ConfigError(f"{group}.name: {e}") from None
        check_choices(group, node, registry.get(node.name))
    check_pairing(cfg)


def check_choices(group: str, node: DictConfig, component: type) -> None:
    """Settings that name one of a few kinds (a component's `CHOICES`), checked before it is built."""
    for key, allowed in getattr(component, "CHOICES", {}).items():
        value = node.get(key)
        if value is not None and value not in allowed:
            raise ConfigError(f"{group}.{key}={value} is unknown for {group}={node.name}; allowed: {', '.join(allowed)}")


def check_pairing(cfg: DictConfig) -> None:
    """The strategy's `needs` (one role per group at most) against what each role group names."""
    from crilx.replay import REPLAYS

    needs = {role.group: role for role in REPLAYS.get(cfg.replay.name).needs}
    head = f"method {cfg.method.name}: replay '{cfg.replay.name}'"
    for group, names in role_groups().items():
        node, need = cfg.get(group), needs.get(group)
        if need is None:
            if node is not None:
                raise ConfigError(f"{head} uses no {group}, but {group}={node.name} is set; allowed: no {group} "
                                  f"(drop {group}=..., or ~{group})")
            continue
        allowed = f"allowed: {', '.join(f'{group}={n}' for n in need.registry.names())}"
        if node is None:
            raise ConfigError(f"{head} needs a {need.title} as {group}, but none is chosen; {allowed}")
        have = names.role_of(node.name)
        if have is not need:
            raise ConfigError(f"{head} needs a {need.title} as {group}, but {group}={node.name} is a {have.title}; "
                              f"{allowed}")


def check_tasks(cfg: DictConfig) -> None:
    """The sequence is not empty and every task is known to its source."""
    from crilx.sources import source_of

    if not tasks_of(cfg):
        raise ConfigError("task_sequence.tasks is empty; list at least one task")
    known = source_of(cfg).known_tasks(cfg)
    for task in tasks_of(cfg):
        if task not in known:
            raise ConfigError(
                f"task_sequence.tasks: unknown task '{task}'; known: {', '.join(known) or '(none imported yet)'}"
            )
