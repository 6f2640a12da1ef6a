"""What a policy sample costs at batch 32 and at batch 16: the bench's policy pipeline (`bench_policy`: a
`PolicyTrainer.fit` with the paper's augmentations) on 1,280 samples at each batch, alternating, five rounds, one
thread; prints each round's milliseconds a sample and the median.

    python experiments/ceiling/probes/batch_cost.py        (output: batch_cost.txt)

Why: `train.batch_size=16` at the same epochs makes twice the updates over the same samples; it costs no more
policy time only if a sample costs the same at either batch."""
import torch

from crilx.bench.run import bench_policy
from crilx.machine import describe

if __name__ == "__main__":
    torch.set_num_threads(1)
    ms: dict[int, list[float]] = {32: [], 16: []}
    for _ in range(5):
        for batch in ms:
            ms[batch].append(round(1e3 / bench_policy(1280 // batch, batch, torch.device("cpu"))["pipeline_samples_s"], 2))
    cpu = describe()
    print(f"# {cpu['cpu']} ({', '.join(cpu['isa'])}), one thread")
    for batch, values in ms.items():
        print(f"batch {batch}: ms a sample, each round {values}, median {sorted(values)[2]}")
