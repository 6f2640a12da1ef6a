"""Frame generators (WGAN-GP, VAE): the interface, exact resumption, determinism and a learnability check."""

import copy

import numpy as np
import pytest
import torch

from crilx.frames import to_numpy, to_tensor
from crilx.models import FRAME_GENERATORS
from crilx.models.wgangp import ConditionalCritic, group_std

torch.set_num_threads(1)
CPU = torch.device("cpu")
TINY = {
    "wgangp": {"base_channels": 8, "z_dim": 16, "sample_batch": 4},
    "vae": {"base_channels": 8, "z_dim": 8, "sample_batch": 4},
}


def _data(n: int = 32, seed: int = 0) -> tuple[np.ndarray, np.ndarray]:
    rng = np.random.default_rng(seed)
    return rng.integers(0, 256, (n, 64, 64, 3), dtype=np.uint8), np.arange(n) % 2


def _build(name: str, seed: int = 0, **extra):
    return FRAME_GENERATORS.build(name, num_tasks=2, device=CPU, seed=seed, **TINY[name], **extra)


def test_registered():
    assert {"wgangp", "vae"} <= set(FRAME_GENERATORS.names())


def test_convert_round_trip():
    frames, _ = _data(4)
    x = to_tensor(frames, CPU)
    assert x.shape == (4, 3, 64, 64) and x.dtype == torch.float32
    assert x.min() >= -1 and x.max() <= 1
    assert np.array_equal(to_numpy(x), frames)


@pytest.mark.parametrize("name", ["wgangp", "vae"])
def test_fit_and_sample_shapes(name):
    gen = _build(name, betas=[0.5, 0.999])  # lists as configs give them
    frames, tasks = _data()
    seen = []
    summary = gen.fit(frames, tasks, steps=4, batch_size=8, log=seen.append)
    assert summary["seconds"] > 0 and all(np.isfinite(v) for v in summary.values())
    for task in (0, 1):
        out = gen.sample(10, task)  # more than sample_batch: batched
        assert out.shape == (10, 64, 64, 3) and out.dtype == np.uint8
    assert gen.sample(0, 0).shape == (0, 64, 64, 3)
    with pytest.raises(ValueError):
        gen.sample(1, 2)
    assert gen.memory_bytes() > 0


@pytest.mark.parametrize("name", ["wgangp", "vae"])
def test_state_dict_resumes_exactly(name):
    frames, tasks = _data()
    straight = _build(name)
    straight.fit(frames, tasks, steps=6, batch_size=8)
    expected = straight.fit(frames, tasks, steps=6, batch_size=8)

    first = _build(name)
    first.fit(frames, tasks, steps=6, batch_size=8)
    state = copy.deepcopy(first.state_dict())
    resumed = _build(name, seed=123)  # different initial weights and RNG: everything must come from the state
    resumed.load_state_dict(state)
    got = resumed.fit(frames, tasks, steps=6, batch_size=8)
    for key in expected:
        if key not in ("seconds", "samples_per_s", "critic_samples_per_s"):
            assert got[key] == expected[key], key
    assert np.array_equal(resumed.sample(3, 1), straight.sample(3, 1))


@pytest.mark.parametrize("name", ["wgangp", "vae"])
def test_same_seed_same_losses(name):
    frames, tasks = _data()
    a = _build(name).fit(frames, tasks, steps=5, batch_size=8)
    b = _build(name).fit(frames, tasks, steps=5, batch_size=8)
    c = _build(name, seed=1).fit(frames, tasks, steps=5, batch_size=8)
    loss = "loss_d" if name == "wgangp" else "loss"
    assert a[loss] == b[loss] and a[loss] != c[loss]


def _two_colours(n: int = 32) -> tuple[np.ndarray, np.ndarray]:
    """Task 0 is a reddish frame, task 1 a bluish one, with a little noise."""
    rng = np.random.default_rng(0)
    tasks = np.arange(n) % 2
    colours = np.array([[200, 40, 40], [40, 40, 200]])
    frames = colours[tasks][:, None, None, :] + rng.integers(-10, 10, (n, 64, 64, 3))
    return frames.clip(0, 255).astype(np.uint8), tasks


def test_vae_learns_task_conditional_colours():
    """120 steps, gaps above 60: at 60 steps one model seed in six drew a red gap of 71 against 124-134; at 120 the six
    draw 87-159 (AMD EPYC with AVX-512; a generator blind to the task draws the same colour for both, a gap near 0)."""
    frames, tasks = _two_colours()
    gen = _build("vae")
    gen.fit(frames, tasks, steps=120, batch_size=16)
    red, blue = gen.sample(16, 0).reshape(-1, 3).mean(0), gen.sample(16, 1).reshape(-1, 3).mean(0)
    assert red[0] - blue[0] > 60 and blue[2] - red[2] > 60, (red, blue)


def test_wgangp_learns_task_conditional_colours():
    frames, tasks = _two_colours()
    # 150 steps: past the regime where the outcome hangs on floating-point details (60 steps at lr 5e-3
    # separated the colours on AVX2 and not on AVX-512/AMX); here the gaps are about 3x the threshold on both
    gen = _build("wgangp", lr=2e-3, n_critic=1)
    gen.fit(frames, tasks, steps=150, batch_size=8)
    red, blue = gen.sample(16, 0).reshape(-1, 3).mean(0), gen.sample(16, 1).reshape(-1, 3).mean(0)
    assert red[0] - blue[0] > 50 and blue[2] - red[2] > 50, (red, blue)


@pytest.mark.parametrize("conditioning", ["projection", "planes"])
def test_critic_sees_the_task(conditioning):
    torch.manual_seed(0)
    critic = ConditionalCritic(num_tasks=3, base=8, conditioning=conditioning)
    if critic.embed is not None:
        torch.nn.init.normal_(critic.embed.weight)
    x = torch.randn(4, 3, 64, 64)
    a, b = critic(x, torch.zeros(4, dtype=torch.long)), critic(x, torch.full((4,), 2))
    assert a.shape == (4,) and not torch.allclose(a, b)
    with pytest.raises(ValueError, match="batch norm"):
        ConditionalCritic(num_tasks=3, base=8, norm="batch")


def test_task_bias_draws_each_tasks_mean_scene_from_the_first_step():
    frames, tasks = _two_colours()
    gen = _build("wgangp", task_bias=True)
    gen.fit(frames, tasks, steps=1, batch_size=8)  # one step: the weights know nothing, the bias does
    for task in (0, 1):
        got = gen.sample(8, task).reshape(-1, 3).mean(0)
        want = frames[tasks == task].reshape(-1, 3).mean(0)
        assert np.abs(got - want).max() < 25, (task, got, want)
    before = gen.gen.task_bias.bias.detach().clone()
    gen.fit(frames[tasks == 0], tasks[tasks == 0], steps=1, batch_size=8)  # set once a task, then only trained
    assert torch.allclose(gen.gen.task_bias.bias[1], before[1])
    plain = _build("wgangp")
    assert gen.memory_bytes() - plain.memory_bytes() >= 2 * (2 * 3 * 64 * 64 * 4)  # in the live and averaged copies
    assert plain.gen.task_bias is None and not any("task_bias" in k for k in plain.gen.state_dict())


def test_task_bias_modes_draw_each_scene_of_a_task_from_the_first_step():
    # task 0: a bright square on the left in half of its frames, on the right in the other half; task 1: flat
    rng = np.random.default_rng(0)
    frames = np.full((48, 64, 64, 3), 60, np.uint8) + rng.integers(0, 8, (48, 64, 64, 3)).astype(np.uint8)
    tasks = np.array([0] * 32 + [1] * 16)
    frames[0:32:2, 20:40, 4:24] = 230
    frames[1:32:2, 20:40, 40:60] = 230
    gen = _build("wgangp", task_bias=True, task_bias_modes=2)
    gen.fit(frames, tasks, steps=1, batch_size=8)  # the weights know nothing, the two bias images do
    x = gen.sample(400, 0).astype(float)
    left, right = x[:, 20:40, 4:24].mean((1, 2, 3)), x[:, 20:40, 40:60].mean((1, 2, 3))
    assert ((left > 150) ^ (right > 150)).all()  # every sample is one of the two scenes, not their average
    assert 0.4 < (left > 150).mean() < 0.6  # each bias image as likely as the other
    one = _build("wgangp", task_bias=True)
    one.fit(frames, tasks, steps=1, batch_size=8)
    y = one.sample(50, 0).astype(float)
    assert (y[:, 20:40, 4:24].mean((1, 2, 3)) < 200).all()  # one bias image: the average scene, both squares faint
    flat = gen.sample(50, 1).astype(float)[:, 20:40, 4:60].mean()
    assert abs(flat - 63.5) < 25  # a task of one scene: both its bias images are that scene
    assert gen.memory_bytes() - one.memory_bytes() >= 2 * (2 * 3 * 64 * 64 * 4)  # one more image a task, twice
    twice = []
    for _ in range(2):
        again = _build("wgangp", task_bias=True, task_bias_modes=2)
        again.fit(frames, tasks, steps=1, batch_size=8)
        twice.append(again.sample(16, 0))
    assert np.array_equal(*twice)  # the same frames, the same images


def test_principal_group_means_average_equal_groups_never_single_frames():
    from crilx.models.dcgan import principal_group_means

    x = torch.arange(10, dtype=torch.float32)[:, None] * torch.ones(1, 5)  # ten frames on a line
    means = principal_group_means(x, 2)
    assert sorted(means[:, 0].tolist()) == [2.0, 7.0]  # the means of frames 0-4 and 5-9
    few = principal_group_means(x[:5], 4)  # five frames: two groups at most, repeated to fill four
    assert len(few) == 4 and len(set(few[:, 0].tolist())) == 2
    assert torch.equal(principal_group_means(x, 1)[0], x.mean(0))


def test_task_bias_and_augment_resume_exactly():
    frames, tasks = _data()
    kw = {"task_bias": True, "augment": ["color", "translation", "cutout"]}
    straight = _build("wgangp", **kw)
    straight.fit(frames, tasks, steps=4, batch_size=8)
    expected = straight.fit(frames, tasks, steps=4, batch_size=8)
    first = _build("wgangp", **kw)
    first.fit(frames, tasks, steps=4, batch_size=8)
    resumed = _build("wgangp", seed=9, **kw)
    resumed.load_state_dict(copy.deepcopy(first.state_dict()))
    got = resumed.fit(frames, tasks, steps=4, batch_size=8)
    assert got["loss_d"] == expected["loss_d"]
    assert np.array_equal(resumed.sample(3, 1), straight.sample(3, 1))


def test_unknown_gan_augmentation_is_refused_in_one_line():
    with pytest.raises(ValueError, match="unknown GAN augmentation flip; known: color, translation, cutout"):
        _build("wgangp", augment=["flip"])


def test_gradient_penalty_on_a_subset_of_the_batch():
    frames, tasks = _data()
    seen: list[int] = []
    gen = _build("wgangp", gp_samples=3)
    gen.critic.register_forward_hook(lambda _m, args, _out: seen.append(len(args[0])))
    gen.fit(frames, tasks, steps=2, batch_size=8)
    assert seen[:2] == [16, 3]  # real and fake together, then the penalty's interpolates only
    full, whole = _build("wgangp"), _build("wgangp", gp_samples=8)  # a subset as large as the batch is the paper's
    a, b = full.fit(frames, tasks, steps=3, batch_size=8), whole.fit(frames, tasks, steps=3, batch_size=8)
    assert a["loss_d"] == b["loss_d"] and a["gp"] == b["gp"]
    assert gen.fit(frames, tasks, steps=1, batch_size=8)["gp"] >= 0
    fewer = _build("wgangp", gp_samples=3).fit(frames, tasks, steps=3, batch_size=8)
    assert fewer["gp"] != a["gp"] and fewer["loss_d"] != a["loss_d"]  # the subset is what the penalty sees
    with pytest.raises(ValueError, match="gp_samples must be a positive number"):
        _build("wgangp", gp_samples=0)


def test_group_std_is_the_spread_within_each_group():
    h = torch.tensor([[1.0, 5.0], [3.0, 5.0], [7.0, 0.0], [7.0, 4.0]])
    got = group_std(h, torch.tensor([0, 0, 1, 1]))
    assert torch.allclose(got, torch.tensor([[1.0, 0.0], [1.0, 0.0], [0.0, 2.0], [0.0, 2.0]]), atol=1e-3)
    alone = group_std(h, torch.tensor([0, 1, 2, 3]))  # a group of one sample has no spread, real or fake
    assert torch.allclose(alone, torch.zeros_like(h), atol=1e-3)


@pytest.mark.parametrize("batch_std", ["mean", "features"])
def test_critic_batch_std_scores_a_frame_by_its_groups_spread(batch_std):
    torch.manual_seed(0)
    critic = ConditionalCritic(num_tasks=2, base=8, batch_std=batch_std)
    torch.nn.init.normal_(critic.head.weight)
    x, task = torch.randn(4, 3, 64, 64), torch.tensor([0, 0, 1, 1])
    base = critic(x, task)
    same = x.clone()
    same[1] = x[0]  # task 0's two frames collapse into one
    collapsed = critic(same, task)
    assert not torch.allclose(base[0], collapsed[0])  # a frame's score depends on its task's spread
    assert torch.allclose(base[2:], collapsed[2:])  # and not on another group's frames
    apart = critic(same, task, torch.tensor([0, 1, 2, 3]))  # groups of one: no spread to see
    assert torch.allclose(apart[0], critic(same[:1], task[:1], torch.tensor([0])))
    plain = ConditionalCritic(num_tasks=2, base=8)
    assert torch.allclose(plain(same, task)[0], plain(x, task)[0])  # the paper's critic scores frames alone


def test_wgangp_with_batch_std_trains_resumes_and_refuses_unknown_kinds():
    frames, tasks = _data()
    straight = _build("wgangp", batch_std="features")
    straight.fit(frames, tasks, steps=4, batch_size=8)
    expected = straight.fit(frames, tasks, steps=4, batch_size=8)
    first = _build("wgangp", batch_std="features")
    first.fit(frames, tasks, steps=4, batch_size=8)
    resumed = _build("wgangp", seed=9, batch_std="features")
    resumed.load_state_dict(copy.deepcopy(first.state_dict()))
    assert resumed.fit(frames, tasks, steps=4, batch_size=8)["loss_d"] == expected["loss_d"]
    plain = _build("wgangp")
    assert straight.critic.head.in_features == 2 * plain.critic.head.in_features  # the option reaches the critic
    one, alone = _build("wgangp", batch_std="features"), _build("wgangp")
    assert np.isfinite(expected["gp"]) and one.fit(frames, tasks, 1, 8)["loss_d"] != alone.fit(frames, tasks, 1, 8)["loss_d"]
    with pytest.raises(ValueError, match="unknown critic batch_std 'std'; known: none, mean, features"):
        _build("wgangp", batch_std="std")


@pytest.mark.parametrize("n_critic,steps,want", [(5, 10, [2, 2]), (3, 5, [1, 2])])
def test_wgangp_summary_counts_its_generator_updates_across_fits(n_critic, steps, want):
    frames, tasks = _data()
    gen = _build("wgangp", n_critic=n_critic)
    got = [gen.fit(frames, tasks, steps=steps, batch_size=8)["generator_updates"] for _ in range(2)]
    assert got == want and gen.generator_steps == sum(want)  # every n_critic-th critic update, counted over fits
