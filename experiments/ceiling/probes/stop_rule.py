"""One checkpoint's closed-loop success under several stop rules (stop_rule.txt was made with it).

usage: python stop_rule.py RUN_DIR/checkpoints/stage1.pt TASK argmax,0.5,0.9,1.01 [KEY=VALUE,...]
(argmax: plain argmax; a number: eval.stop_threshold; above 1: never stop). The run's own 30 evaluation resets; the
last argument sets the run's `data.env` settings where they are not the defaults (grip=task,object_marker=true).
"""

import sys
from concurrent.futures import ProcessPoolExecutor


def rollouts(ckpt: str, task: str, seeds: tuple[int, ...], threshold: float | None, env: dict) -> list[str]:
    import torch

    from crilx.eval.success import RolloutJob, run_policy
    from crilx.experts import step_cap
    from crilx.models.policy import POLICIES
    from crilx.sim.env import DiscreteEnv, EnvSettings

    torch.set_num_threads(1)
    policy = POLICIES.build("cnn")
    policy.load_state_dict(torch.load(ckpt, weights_only=False)["parts"]["trainer"]["policy"])
    episodes = run_policy(DiscreteEnv(task, EnvSettings(**env)), policy, torch.device("cpu"), RolloutJob(task, seeds, step_cap(task),
                                                                                      threshold))
    return [e.end for e in episodes]


if __name__ == "__main__":
    from crilx.eval.success import eval_seeds

    ckpt, task, rules = sys.argv[1], sys.argv[2], sys.argv[3].split(",")
    env = {}
    for item in (sys.argv[4].split(",") if len(sys.argv) > 4 else []):
        key, _, value = item.partition("=")
        env[key] = {"true": True, "false": False}.get(value, value)
    seeds = eval_seeds(1000, task, 30)
    with ProcessPoolExecutor(2) as pool:
        for rule in rules:
            threshold = None if rule == "argmax" else float(rule)
            ends = sum(pool.map(rollouts, [ckpt] * 2, [task] * 2, [seeds[0::2], seeds[1::2]], [threshold] * 2, [env] * 2), [])
            print(f"{task} rule {rule}: success {ends.count('success') / len(ends):.2f} stop {ends.count('stop')} "
                  f"cap {ends.count('cap')}", flush=True)
