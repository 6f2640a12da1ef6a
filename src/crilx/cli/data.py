"""`crilx-data`: check the experts, collect, import and look at demonstrations.

User mistakes (an unknown task, a bad override, a malformed import, a path that cannot be
read or written) end with one line on stderr and exit status 2, never a traceback; `experts`
exits 1 when an expert is unreliable.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any

SUCCESS_BAR = 0.95  # below this an expert is not good enough to supply demonstrations


class UsageError(Exception):
    """A mistake in what the user asked for; printed as one line."""


def _compose(args: argparse.Namespace, overrides: list[str]) -> Any:
    """The config of these overrides; its data.root joins the paths a filesystem error is reported against."""
    from crilx.config import compose_config

    cfg = compose_config(overrides)
    args.paths.setdefault("data.root", cfg.data.root)
    return cfg


def _paper_tasks() -> list[str]:
    """The paper's sequence, as the config lists it, restricted to tasks with an expert; then any other expert."""
    from omegaconf import OmegaConf

    from crilx.config import CONF_DIR
    from crilx.experts import known_tasks

    paper = [str(t) for t in OmegaConf.load(CONF_DIR / "task_sequence" / "metaworld10.yaml").tasks]
    known = known_tasks()
    return [t for t in paper if t in known] + [t for t in known if t not in paper]


# -- experts -----------------------------------------------------------------------------------


def cmd_experts(args: argparse.Namespace) -> int:
    from crilx.data.collect import expert_report

    tasks = args.tasks or _paper_tasks()
    if not tasks:
        raise UsageError("no experts are registered")
    report = expert_report(tasks, args.episodes, seed=args.seed, workers=args.workers, progress=not args.json)
    if args.json:
        print(json.dumps({"tasks": report}))
    else:
        print(f"{'task':<22}{'success':>9}{'mean_len':>10}{'min':>6}{'max':>6}")
        for r in report:
            mean = "-" if r["mean_len"] is None else f"{r['mean_len']:.1f}"
            lo, hi = ("-" if r[k] is None else str(r[k]) for k in ("min_len", "max_len"))
            print(f"{r['task']:<22}{r['success_rate']:>9.2f}{mean:>10}{lo:>6}{hi:>6}")
    weak = [r["task"] for r in report if r["success_rate"] < SUCCESS_BAR]
    if weak:
        print(f"experts under {SUCCESS_BAR:.2f} success: {', '.join(weak)}", file=sys.stderr)
        return 1
    return 0


# -- collect -------------------------------------------------------------------------------------


def _summary(store: Any, spec: Any) -> str:
    m = store.manifest(spec)
    rate = m["expert_success_rate"]
    rate_s = "imported" if rate is None else f"expert success {rate:.2f} ({m['episodes']}/{m['episodes_attempted']})"
    ln = m["lengths"]
    return (
        f"{spec.task:<22} {m['episodes']:>4} episodes {m['frames']:>6} frames  "
        f"len {ln['min']}/{ln['mean']:.1f}/{ln['max']}  {rate_s}  {store.path(spec)}"
    )


def cmd_collect(args: argparse.Namespace) -> int:
    from crilx.data.collect import collect
    from crilx.data.store import DemoStore
    from crilx.sources import specs_from_config

    cfg = _compose(args, args.overrides)
    name = cfg.task_sequence.get("name")
    if name != "metaworld":
        raise UsageError(f"task_sequence={name} has nothing to collect; collection is for Meta-World tasks")
    specs = specs_from_config(cfg)
    store = DemoStore(cfg.data.root)
    collect(specs, store, workers=int(cfg.data.workers), progress=bool(cfg.get("progress", True)))
    print(f"demonstrations in {store.root}")
    for spec in specs:
        print(_summary(store, spec))
    return 0


# -- import --------------------------------------------------------------------------------------


def cmd_import(args: argparse.Namespace) -> int:
    from crilx.data.importers import import_source
    from crilx.data.store import DemoStore

    root = args.root if args.root is not None else _compose(args, []).data.root
    store = DemoStore(root)
    spec = import_source(Path(args.src), args.task, store)
    print(_summary(store, spec))
    return 0


# -- show ----------------------------------------------------------------------------------------


def _unknown_task(task: str, store: Any) -> UsageError:
    from crilx.experts import known_tasks

    known = sorted(set(known_tasks()) | set(store.imported_tasks()))
    return UsageError(f"unknown task '{task}'; known: {', '.join(known)}")


def cmd_show(args: argparse.Namespace) -> int:
    from crilx.config import tasks_of
    from crilx.data.collect import collect
    from crilx.data.show import show
    from crilx.data.store import DemoStore
    from crilx.experts import known_tasks
    from crilx.sources import source_of, spec_for_task

    cfg = _compose(args, args.overrides)
    store = DemoStore(cfg.data.root)
    if args.task in [str(t) for t in tasks_of(cfg)]:  # the configured sequence's own source
        trajs = source_of(cfg).demonstrations(cfg, [args.task])[0]
    elif args.task in store.imported_tasks():
        trajs = store.load_imported(args.task)
    elif args.task in known_tasks():  # a Meta-World task outside the sequence: its expert's demonstrations
        spec = spec_for_task(args.task, cfg)
        trajs = collect([spec], store, workers=int(cfg.data.workers), progress=bool(cfg.get("progress", True)))[
            args.task
        ]
    else:
        raise _unknown_task(args.task, store)
    out = Path(args.out) if args.out else Path(f"{args.task}-demos.png")
    show(trajs, out, episodes=args.episodes, strip=args.strip)
    print(f"wrote {out} ({min(args.episodes, trajs.num_episodes)} of {trajs.num_episodes} episodes)")
    return 0


# -- entry point ---------------------------------------------------------------------------------


def _positive_int(text: str) -> int:
    try:
        v = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a positive integer, got '{text}'") from None
    if v < 1:
        raise argparse.ArgumentTypeError(f"expected a positive integer, got {v}")
    return v


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="crilx-data", description=__doc__.splitlines()[0])
    sub = p.add_subparsers(dest="command", required=True)

    e = sub.add_parser("experts", help="success rate and episode lengths of the scripted experts")
    e.add_argument("--tasks", nargs="+", metavar="T", help="tasks to check (default: the paper's ten, if registered)")
    e.add_argument("--episodes", type=_positive_int, default=20, help="fresh resets per task (default 20)")
    e.add_argument("--workers", type=_positive_int, default=2)
    e.add_argument("--seed", type=int, default=0)
    e.add_argument("--json", action="store_true", help='print {"tasks": [...]} instead of a table')
    e.set_defaults(func=cmd_experts)

    c = sub.add_parser("collect", help="collect the demonstrations a training config needs (only what is missing)")
    c.add_argument("overrides", nargs="*", metavar="OVERRIDE", help="Hydra overrides, e.g. preset=paper data.root=DIR")
    c.set_defaults(func=cmd_collect)

    i = sub.add_parser("import", help="import your own demonstrations (rolloutK/ folders or a .npz)")
    i.add_argument("src", help="a folder of rolloutK/ folders, or a .npz with frames, actions, episode_ends")
    i.add_argument("--task", required=True, help="the name the demonstrations are stored and found under")
    i.add_argument("--root", default=None, help="store root (default: the config's data.root)")
    i.set_defaults(func=cmd_import)

    s = sub.add_parser("show", help="write a PNG contact sheet of a task's demonstrations")
    s.add_argument("task")
    s.add_argument("--out", default=None, help="PNG to write (default: TASK-demos.png)")
    s.add_argument("--episodes", type=_positive_int, default=4)
    s.add_argument("--strip", type=_positive_int, default=8, help="frames shown per episode after the first")
    s.add_argument("overrides", nargs="*", metavar="OVERRIDE", help="Hydra overrides, e.g. data.root=DIR")
    s.set_defaults(func=cmd_show)
    return p


def _one_line(e: BaseException) -> str:
    text = " ".join(str(e).split()) or type(e).__name__
    cause = e.__cause__
    if cause is not None and str(cause):  # Hydra puts the reason in the cause ("could not be converted ...")
        first = str(cause).strip().splitlines()[0]
        text = f"{text}: {first}"
    return text


def main(argv: list[str] | None = None) -> int:
    from hydra.errors import HydraException
    from omegaconf.errors import OmegaConfBaseException

    from crilx.cli.errors import path_error
    from crilx.data.importers import DemoImportError
    from crilx.data.store import StoreError
    from crilx.registry import UnknownComponentError

    parser = build_parser()
    args, extra = parser.parse_known_args(argv)
    # overrides may come after options (`show TASK --out x.png data.root=DIR`): argparse leaves those over
    stray = [a for a in extra if a.startswith("-") or not hasattr(args, "overrides")]
    if stray:
        parser.error(f"unrecognized arguments: {' '.join(stray)}")
    if extra:
        args.overrides = [*args.overrides, *extra]
    # the paths given on this command line, by the option that gave them (data.root joins once composed)
    args.paths = {f"--{k}" if k != "src" else "SRC": getattr(args, k, None) for k in ("src", "root", "out")}
    try:
        return int(args.func(args))
    except OSError as e:
        line = path_error(e, args.paths)
        if line is None:
            raise
        print(f"error: {line}", file=sys.stderr)
        return 2
    except (UsageError, UnknownComponentError, StoreError, DemoImportError) as e:
        print(f"error: {_one_line(e)}", file=sys.stderr)
        return 2
    except (HydraException, OmegaConfBaseException) as e:
        print(f"error: bad configuration: {_one_line(e)}", file=sys.stderr)
        return 2
    except ValueError as e:  # settings our own checks reject (episode counts, env settings, names)
        print(f"error: {_one_line(e)}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("interrupted; finished attempts are kept and a rerun continues from them", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
