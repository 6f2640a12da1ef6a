"""What a policy sample costs at batch 32 and at batch 16: `PolicyTrainer.fit` on 1,280 samples at each batch,
alternating, five rounds, one thread; prints each round's milliseconds a sample and the median.

    python experiments/ceiling/probes/batch_cost.py        (output: batch_cost.txt)

Why: `train.batch_size=16` at the same epochs makes twice the updates over the same samples; it costs no more
policy time only if a sample costs the same at either batch."""
import time

import torch

from crilx.bench.run import _fake
from crilx.models.policy import CNNPolicy
from crilx.train.augment import AugmentConfig
from crilx.train.policy_trainer import PolicyTrainer

if __name__ == "__main__":
    torch.set_num_threads(1)
    data = _fake(1200)
    torch.manual_seed(0)
    trainer = PolicyTrainer(CNNPolicy(), 1e-3, AugmentConfig(), torch.device("cpu"), seed=0, weight_average=0.99)
    seconds: dict[int, list[float]] = {32: [], 16: []}
    for _ in range(5):
        for batch in seconds:
            start = time.perf_counter()
            trainer.fit(data, 1280 // batch, batch)
            seconds[batch].append(time.perf_counter() - start)
    for batch, values in seconds.items():
        ms = [round(v / 1280 * 1e3, 2) for v in values]
        print(f"batch {batch}: ms a sample, each round {ms}, median {sorted(ms)[2]}")
