"""Fits made once: a fit whose inputs match an earlier one's is loaded, and nothing it reports or leaves differs."""

from __future__ import annotations

import json

import numpy as np
import torch

from conftest import run_tiny
from crilx.models.registry import PREDICTORS, TRAJECTORY_GENERATORS
from crilx.synthetic import demonstrations
from crilx.train.fit_cache import FitCache, digest


def _predictor(lr: float = 2e-4):
    return PREDICTORS.build("encdec", num_tasks=2, num_actions=7, device="cpu", seed=3, base_channels=8,
                            skips=True, rollout_steps=2, lr=lr)


def _data():
    return demonstrations("synth-red", 3, seed=0).with_task(0)


def _fit(cache: FitCache, pred, data, steps: int = 4):
    return cache.once(pred, (data, steps, 8), lambda: pred.fit(data, steps, 8), "predictor")


class _Weights:
    """The smallest part: a few numbers, their state, and a count of fits made (its fit is the subclass's)."""

    def __init__(self) -> None:
        self.w = torch.zeros(3)
        self.made = 0

    def state_dict(self):
        return {"w": self.w.clone()}

    def load_state_dict(self, s):
        self.w = s["w"].clone()


def test_a_fit_made_again_is_loaded_and_leaves_the_part_as_the_fit_does(tmp_path):
    cache, data = FitCache(tmp_path / "fits"), _data()
    made, twin = _predictor(), _predictor()
    first, loaded = _fit(cache, made, data)
    again, hit = _fit(cache, twin, data)
    assert (loaded, hit) == (False, True) and (cache.misses, cache.hits) == (1, 1)
    assert again == first
    # every attribute of the part -- weights, Adam moments, random stream, guard, loop step, modes -- as computed
    assert digest(twin) == digest(made)
    x = torch.rand(2, 3, 64, 64) * 2 - 1
    a, t = torch.tensor([1, 2]), torch.tensor([0, 0])
    assert torch.equal(made.step(x, a, t), twin.step(x, a, t))


def test_a_fit_of_other_data_settings_or_state_is_made_not_loaded(tmp_path):
    cache, data = FitCache(tmp_path / "fits"), _data()
    _fit(cache, _predictor(), data)
    frames = data.frames.copy()
    frames[0, 0, 0, 0] ^= 1  # one pixel of one frame
    other = type(data)(frames, data.actions, data.episode_ends, data.task)
    assert not _fit(cache, _predictor(), other)[1]
    assert not _fit(cache, _predictor(lr=3e-4), data)[1]
    assert not _fit(cache, _predictor(), data, steps=5)[1]
    moved = _predictor()
    _fit(FitCache(None), moved, data)  # the same part after a fit is another input
    assert not _fit(cache, moved, data)[1]
    assert cache.hits == 0 and cache.misses == 5


def test_a_fit_that_draws_from_the_global_stream_is_loaded_only_from_the_same_state(tmp_path):
    class Noisy(_Weights):
        """A part whose fit draws from torch's process-wide stream."""

        def fit(self) -> float:
            self.w = self.w + torch.randn(3)
            return float(self.w.sum())

    cache = FitCache(tmp_path / "fits")
    torch.manual_seed(0)
    made = Noisy()
    result, _ = cache.once(made, (), made.fit)
    after = torch.randn(1)
    torch.manual_seed(0)
    twin = Noisy()
    again, hit = cache.once(twin, (), twin.fit)
    assert hit and again == result and torch.equal(twin.w, made.w)
    assert torch.equal(torch.randn(1), after), "a loaded fit leaves the stream where the fit left it"
    torch.manual_seed(1)
    assert not cache.once(Noisy(), (), Noisy().fit)[1]


def test_a_damaged_entry_is_made_again_not_trusted(tmp_path):
    cache, data = FitCache(tmp_path / "fits"), _data()
    first, _ = _fit(cache, _predictor(), data)
    (entry,) = (tmp_path / "fits").rglob("*.pt")
    entry.write_bytes(entry.read_bytes()[:100])
    again, hit = _fit(cache, _predictor(), data)
    assert not hit and again["updates"] == first["updates"]
    assert _fit(cache, _predictor(), data)[1], "the damaged entry was replaced"


def test_methods_of_a_sweep_share_their_first_policy_fit_and_report_what_they_would_alone(tmp_path):
    run_tiny(tmp_path / "shared", "finetune")
    shared = run_tiny(tmp_path / "shared", "cril_vae")
    alone = run_tiny(tmp_path / "alone", "cril_vae", "fit_cache=null")
    assert [s["policy_reused"] for s in shared["spent"]["stages"]] == [True, False]
    assert [s["policy_reused"] for s in alone["spent"]["stages"]] == [False, False]
    for key in ("accuracy", "success", "curve", "replay_stats", "rollouts", "data_access"):
        assert json.dumps(shared[key], sort_keys=True) == json.dumps(alone[key], sort_keys=True), key
    assert [s["policy_updates"] for s in shared["spent"]["stages"]] == [
        s["policy_updates"] for s in alone["spent"]["stages"]]
    assert shared["config_digest"] == alone["config_digest"], "where fits are kept does not change a run's identity"
    assert np.isfinite(shared["spent"]["wall_seconds"])


def test_a_run_that_needs_a_fit_another_is_making_waits_for_it_and_loads_it(tmp_path):
    import threading
    import time

    class Slow(_Weights):
        def fit(self) -> float:
            time.sleep(0.5)
            self.w = self.w + 1
            self.made += 1
            return float(self.w.sum())

    cache = FitCache(tmp_path / "fits")
    first, second = Slow(), Slow()
    out: dict[str, tuple] = {}
    maker = threading.Thread(target=lambda: out.update(a=cache.once(first, ("same",), first.fit)))
    maker.start()
    time.sleep(0.1)
    out["b"] = cache.once(second, ("same",), second.fit)
    maker.join()
    assert out["a"] == (3.0, False) and out["b"] == (3.0, True)
    assert (first.made, second.made) == (1, 0) and torch.equal(second.w, first.w)


def test_the_digest_names_contents_not_addresses():
    def make(k):
        return lambda x: (lambda y: x + y + k)  # a nested function: its repr would carry an address

    assert digest(make(1)) == digest(make(1)) and digest(make(1)) != digest(make(2))
    a, b = torch.zeros(3), torch.zeros(3)
    assert digest({"x": a, "y": (1, 2)}) == digest({"y": (1, 2), "x": b.clone()})
    assert digest([a, a]) != digest([a, b]), "one object met twice is not two equal objects"
    assert digest(torch.zeros(3)) != digest(torch.zeros(3, dtype=torch.float64))


def test_a_video_generator_fit_is_loaded_too(tmp_path):
    """MoCoGAN's GRU holds weak references to its own weights: named by what they point at, its fits are cached."""
    def build():
        return TRAJECTORY_GENERATORS.build("mocogan_whole", num_tasks=2, seed=1, gen_base=4, critic_base=4,
                                           clip_len=13, n_critic=2, dim_content=6, dim_motion=4, task_bias=True)

    cache, data = FitCache(tmp_path / "fits"), _data()
    made, twin = build(), build()
    first, loaded = cache.once(made, (data, 3, 4), lambda: made.fit(data, 3, 4), "generator")
    again, hit = cache.once(twin, (data, 3, 4), lambda: twin.fit(data, 3, 4), "generator")
    assert (loaded, hit) == (False, True) and again == first and digest(twin) == digest(made)
    nxt = [m.fit(data, 2, 4) for m in (made, twin)]
    assert nxt[0]["loss_critic"] == nxt[1]["loss_critic"] and nxt[0]["generator_updates"] == nxt[1]["generator_updates"]
