"""The scripted expert's success on the evaluation resets: the ceiling a policy's success is read against.

It depends only on the task, the resets and the expert, not on the run, so it is
computed once and cached beside the demonstrations.
"""

from __future__ import annotations

import hashlib
import json
from pathlib import Path
from typing import Any

import numpy as np

from crilx.eval.success import RolloutJob, run_expert_job
from crilx.io import atomic_write_json


def ceiling_key(job: RolloutJob, expert: Any, env_settings: Any) -> str:
    text = json.dumps([job.task, list(job.seeds), job.cap, getattr(expert, "version", ""), repr(env_settings)])
    return hashlib.sha256(text.encode()).hexdigest()[:16]


def expert_ceiling(env: Any, expert: Any, job: RolloutJob, cache_dir: Path | None) -> float:
    path = None
    if cache_dir is not None:
        path = Path(cache_dir) / "ceilings" / f"{job.task}-{ceiling_key(job, expert, getattr(env, 'settings', None))}.json"
        if path.exists():
            try:
                return float(json.loads(path.read_text())["success_rate"])
            except (ValueError, KeyError):
                pass  # a damaged cache entry is recomputed
    rate = float(np.mean([e.success for e in run_expert_job(env, expert, job)]))
    if path is not None:
        atomic_write_json(path, {"task": job.task, "episodes": len(job.seeds), "success_rate": rate})
    return rate
