"""`crilx`: the Hydra app that runs one continual experiment per config (or a sweep of them with -m).

Before Hydra starts, the overrides are composed and validated once per swept value,
so a bad setting fails in one line, with a non-zero exit (2), before any run begins;
a filesystem error on out_root or data.root during a run ends the same way.
"""

from __future__ import annotations

import logging
import sys
from pathlib import Path

import hydra
from hydra.core.hydra_config import HydraConfig
from omegaconf import DictConfig

from crilx.cli.errors import path_error
from crilx.config import CONF_DIR, ConfigError, compose_config, group_options
from crilx.validate import validate

log = logging.getLogger("crilx")

EXAMPLE = "crilx +method=cril seed=0,1,2,3,4 -m"
_HYDRA_FLAGS = {"-m", "--multirun", "--cfg", "-c", "--info", "-i", "--help", "-h", "--hydra-help", "--resolve"}


def _user_overrides(argv: list[str]) -> list[str]:
    """KEY=VALUE, +KEY=VALUE and ~KEY (a deletion: `~predictor` leaves a method without one), Hydra's own aside."""
    return [a for a in argv if not a.startswith("-") and ("=" in a or a.startswith("~"))
            and not a.lstrip("+~").startswith("hydra")]


def _expand(overrides: list[str]) -> list[list[str]]:
    """One override list per swept value (others at their first value): enough to catch every bad value."""
    from hydra.core.override_parser.overrides_parser import OverridesParser

    parsed = OverridesParser.create().parse_overrides(overrides)
    first = [f"{o.get_key_element()}={next(iter(o.sweep_string_iterator()))}" if o.is_sweep_override()
             else o.input_line for o in parsed]
    lists = [first]
    for i, o in enumerate(parsed):
        if o.is_sweep_override():
            for v in list(o.sweep_string_iterator())[1:]:
                alt = list(first)
                alt[i] = f"{o.get_key_element()}={v}"
                lists.append(alt)
    return lists


def precheck(argv: list[str]) -> None:
    """Raise ConfigError (one line) if any run of this command line would be misconfigured."""
    overrides = _user_overrides(argv)
    if not any(o.lstrip("+~").split("=")[0] == "method" for o in overrides):
        raise ConfigError(f"no method chosen; use +method=NAME with NAME in: {', '.join(group_options('method'))}; "
                          f"e.g. {EXAMPLE}")
    try:
        expanded = _expand(overrides)
    except Exception as e:  # the override grammar's own message
        raise ConfigError(f"cannot parse overrides: {str(e).splitlines()[0]}") from None
    for ov in expanded:
        try:
            cfg = compose_config(ov)
        except Exception as e:
            raise ConfigError(_one_line(e)) from None
        validate(cfg)


def _one_line(e: Exception) -> str:
    """Hydra's multi-line messages (a header, then one option per line) folded into one line."""
    text = str(e).split("Config search path")[0]
    lines = [ln.strip() for ln in text.splitlines() if ln.strip()]
    if not lines:
        return type(e).__name__
    head, rest = lines[0], lines[1:]
    if rest and rest[0].startswith("Available options"):
        return f"{head}; {rest[0]} {', '.join(rest[1:])}"
    # a typed group takes no new keys: Hydra's "use +KEY=VALUE" hint would only lead to validate's refusal
    lines = [ln for ln in lines if not ln.startswith("To append to your config use")]
    cause = e.__cause__
    if cause is not None and str(cause).strip():
        lines.append(str(cause).strip().splitlines()[0])
    return ": ".join(ln.rstrip(".") for ln in lines)


@hydra.main(config_path=str(CONF_DIR), config_name="config", version_base="1.3")
def _app(cfg: DictConfig) -> None:
    from crilx.run import RunConflictError, train
    from crilx.runlock import RunInUseError

    run_dir = Path(HydraConfig.get().runtime.output_dir)
    try:
        out = train(cfg, run_dir)
    except (RunConflictError, RunInUseError) as e:
        print(f"crilx: error: {e}", file=sys.stderr)
        sys.exit(2)
    except OSError as e:
        line = path_error(e, {"out_root": cfg.out_root, "data.root": cfg.data.root})
        if line is None:
            raise
        print(f"crilx: error: {line}", file=sys.stderr)
        sys.exit(2)
    log.info("%s", done_line(out, run_dir / "results.json"))


def done_line(out: dict, path: Path) -> str:
    """The run's last word: final success (the paper's basic indicator) per task beside the final accuracy."""
    from crilx.metrics import final_average

    def fmt(v: float | None) -> str:
        return "-" if v is None else f"{v:.2f}"

    parts = [f"{out['method']} seed={out['seed']} done:"]
    if out.get("success"):
        last = out["success"][-1]
        per_task = " / ".join(fmt(v) for v in last)
        parts.append(f"final success {fmt(final_average(out['success']))} ({per_task}),")
    acc = final_average(out["accuracy"]) if out.get("accuracy") else None
    parts.append(f"accuracy {'-' if acc is None else f'{acc:.3f}'} -> {path}")
    return " ".join(parts)


def main() -> None:
    argv = sys.argv[1:]
    if not any(a in _HYDRA_FLAGS for a in argv if a not in ("-m", "--multirun")):
        try:
            precheck(argv)
        except ConfigError as e:
            print(f"crilx: error: {e}", file=sys.stderr)
            sys.exit(2)
    _app()


if __name__ == "__main__":
    main()
