"""One checkpoint's closed-loop success under several stop rules (stop_rule.txt was made with it).

usage: python stop_rule.py RUN_DIR/checkpoints/stage1.pt TASK argmax,0.5,0.9,1.01 [KEY=VALUE,...] [--episodes N]
(argmax: plain argmax; a number: eval.stop_threshold; above 1: never stop). The run's own evaluation resets. The
frames are drawn with the run's own `data.env` settings, read from the `results.json` beside its `checkpoints/`
(a policy evaluated on frames it was not trained on says nothing about its stops); KEY=VALUE items override them,
and are the only settings where a run has no results.json (grip=task,object_marker=true).
"""

import json
import sys
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path


def rollouts(ckpt: str, task: str, seeds: tuple[int, ...], threshold: float | None, env: dict, policy: tuple,
             cap: int) -> list[tuple[str, int]]:
    import torch

    from crilx.eval.success import RolloutJob, run_policy
    from crilx.models.policy import POLICIES
    from crilx.sim.env import DiscreteEnv, EnvSettings

    torch.set_num_threads(1)
    net = POLICIES.build(policy[0], **policy[1])
    net.load_state_dict(torch.load(ckpt, weights_only=False)["parts"]["trainer"]["policy"])
    episodes = run_policy(DiscreteEnv(task, EnvSettings(**env)), net, torch.device("cpu"),
                          RolloutJob(task, seeds, cap, threshold))
    return [(e.end, e.length) for e in episodes]


def run_settings(ckpt: str) -> tuple[dict, tuple, dict]:
    """(data.env, (policy name, its arguments), eval) of the run that wrote `ckpt`; the defaults where it left no
    results.json."""
    from omegaconf import OmegaConf

    from crilx.run import policy_spec

    results = Path(ckpt).parent.parent / "results.json"
    if not results.exists():
        return {}, ("cnn", {}), {"seed": 1000, "final_episodes": 30}
    cfg = json.loads(results.read_text())["config"]
    name, kwargs, _ = policy_spec(OmegaConf.create(cfg))
    return dict(cfg["data"]["env"]), (name, kwargs), cfg["eval"]


if __name__ == "__main__":
    from crilx.eval.success import eval_seeds
    from crilx.experts import step_cap

    args = list(sys.argv[1:])
    episodes = None
    if "--episodes" in args:
        i = args.index("--episodes")
        episodes = int(args[i + 1])
        del args[i:i + 2]
    ckpt, task, rules = args[0], args[1], args[2].split(",")
    env, policy, ev = run_settings(ckpt)
    for item in (args[3].split(",") if len(args) > 3 else []):
        key, _, value = item.partition("=")
        env[key] = {"true": True, "false": False}.get(value, value)
    seeds = eval_seeds(int(ev["seed"]), task, episodes or int(ev["final_episodes"]))
    cap = step_cap(task)
    with ProcessPoolExecutor(2) as pool:
        for rule in rules:
            threshold = None if rule == "argmax" else float(rule)
            ends = sum(pool.map(rollouts, [ckpt] * 2, [task] * 2, [seeds[0::2], seeds[1::2]], [threshold] * 2,
                                [env] * 2, [policy] * 2, [cap] * 2), [])
            kinds = [e for e, _ in ends]
            stops = sorted(n for e, n in ends if e == "stop")
            print(f"{task} rule {rule}: success {kinds.count('success') / len(kinds):.2f} stop {kinds.count('stop')} "
                  f"cap {kinds.count('cap')}" + (f" (stops at moves {stops})" if stops else ""), flush=True)
