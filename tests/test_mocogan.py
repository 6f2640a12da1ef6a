"""MoCoGAN video generator: training runs and resumes exactly, sampling honours task and lengths."""

from __future__ import annotations

import numpy as np
import pytest
import torch

from crilx.models.mocogan import EpisodeBank, MoCoGAN
from crilx.models.registry import TRAJECTORY_GENERATORS
from crilx.train.guard import DivergenceError
from crilx.trajectories import Trajectories

TINY = dict(gen_base=4, critic_base=4, clip_len=13, n_critic=2, dim_content=6, dim_motion=4)
LOSSES = ("loss_critic", "loss_generator", "wdist_image", "wdist_video", "gp_image", "gp_video")


def moving_squares(num_episodes: int = 6, num_tasks: int = 2, seed: int = 0) -> Trajectories:
    """Episodes of 20..30 frames: a square sliding right, coloured by task (red, green, ...)."""
    rng = np.random.default_rng(seed)
    episodes, tasks = [], []
    for e in range(num_episodes):
        length, task, row = int(rng.integers(20, 31)), e % num_tasks, int(rng.integers(0, 54))
        frames = np.zeros((length, 64, 64, 3), np.uint8)
        for t in range(length):
            frames[t, row : row + 10, t : t + 10, task % 3] = 255
        actions = np.ones(length, np.int64)
        actions[-1] = 0
        episodes.append((frames, actions))
        tasks.append(task)
    return Trajectories.from_episodes(episodes, tasks)


@pytest.fixture(autouse=True)
def one_thread():
    """Conv3d double-backward is slow under thread contention; one thread keeps each test to seconds."""
    before = torch.get_num_threads()
    torch.set_num_threads(1)
    yield
    torch.set_num_threads(before)


@pytest.fixture(scope="module")
def trajs() -> Trajectories:
    return moving_squares()


def build(seed: int = 0, **over) -> MoCoGAN:
    return TRAJECTORY_GENERATORS.build("mocogan", num_tasks=2, device="cpu", seed=seed, **{**TINY, **over})


def losses(result: dict) -> dict:
    return {k: result[k] for k in LOSSES}


def test_registered_and_validates_hyperparameters() -> None:
    assert isinstance(build(), MoCoGAN)
    with pytest.raises(TypeError):
        build(no_such_option=1)
    with pytest.raises(ValueError, match="clip_len"):
        build(clip_len=8)
    wide_video = build(video_critic_base=8)
    assert wide_video.video_critic.net[0].out_channels == 8
    assert wide_video.image_critic.encoder.net[0].out_channels == TINY["critic_base"]


def test_fit_reports_finite_losses_and_logs(trajs: Trajectories) -> None:
    logged: list[dict] = []
    result = build(log_every=1).fit(trajs, steps=2, batch_size=2, log=logged.append)
    assert result["steps"] == 2 and result["recoveries"] == 0
    assert all(np.isfinite(result[k]) for k in LOSSES)
    assert result["clips_per_s"] > 0
    assert [d["step"] for d in logged] == [1, 2]
    assert "loss_generator" in logged[1] and "loss_generator" not in logged[0]  # n_critic = 2


def test_fit_rejects_unknown_task(trajs: Trajectories) -> None:
    bad = Trajectories(trajs.frames, trajs.actions, trajs.episode_ends, trajs.task + 1)
    with pytest.raises(ValueError, match="task ids"):
        build().fit(bad, steps=1, batch_size=2)


def test_sample_trajectories_shapes_lengths_and_count() -> None:
    model = build()
    out = model.sample_trajectories(3, task_id=1, lengths=np.array([1, 7, 30]))
    assert [o.shape for o in out] == [(1, 64, 64, 3), (7, 64, 64, 3), (30, 64, 64, 3)]
    assert all(o.dtype == np.uint8 for o in out)
    assert model.sample(4, task_id=0).shape == (4, 64, 64, 3)
    assert model.sample_trajectories(0, 0, []) == []
    with pytest.raises(ValueError):
        model.sample_trajectories(2, 0, [5])
    with pytest.raises(ValueError):
        model.sample_trajectories(1, 2, [5])


def test_sampling_depends_on_task_and_is_per_trajectory() -> None:
    model = build()
    state = model.state_dict()
    a = model.sample_trajectories(2, task_id=0, lengths=[10, 4])
    model.load_state_dict(state)
    b = model.sample_trajectories(2, task_id=1, lengths=[10, 4])
    model.load_state_dict(state)
    c = model.sample_trajectories(2, task_id=0, lengths=[10, 10])
    assert not np.array_equal(a[0], b[0])  # same noise, other task: other frames
    # a trajectory does not depend on the others' lengths (only requested steps are rendered, eval-mode norm)
    np.testing.assert_array_equal(a[0], c[0])
    np.testing.assert_array_equal(a[1], c[1][:4])


def test_latents_carry_the_task_one_hot() -> None:
    model = build()
    task = torch.tensor([0, 1, 1])
    z = model.generator.latents(task, 5, torch.Generator().manual_seed(0))
    assert z.shape == (3, 5, model.generator.latent_dim)
    torch.testing.assert_close(z[:, :, -2:], torch.eye(2)[task][:, None, :].expand(-1, 5, -1))
    content = z[:, :, : model.cfg.dim_content]
    torch.testing.assert_close(content, content[:, :1].expand_as(content))  # one content code per clip


def test_state_dict_round_trip_gives_identical_next_losses(trajs: Trajectories) -> None:
    model = build()
    model.fit(trajs, steps=1, batch_size=2)  # odd step count: the n_critic phase must survive the round trip
    state = model.state_dict()
    first = model.fit(trajs, steps=2, batch_size=2)
    resumed = build(seed=123)
    resumed.load_state_dict(state)
    second = resumed.fit(trajs, steps=2, batch_size=2)
    assert losses(first) == losses(second)
    np.testing.assert_array_equal(model.sample(2, 1), resumed.sample(2, 1))
    with pytest.raises(ValueError):
        build(gen_base=8).load_state_dict(state)


def test_seeded_training_is_reproducible_and_sampling_does_not_perturb_it(trajs: Trajectories) -> None:
    a, b, c = build(seed=5), build(seed=5), build(seed=6)
    b.sample_trajectories(3, 0, [12, 3, 8])
    ra, rb, rc = (m.fit(trajs, steps=2, batch_size=2) for m in (a, b, c))
    assert losses(ra) == losses(rb)
    assert losses(ra) != losses(rc)


def test_episode_bank_gathers_contiguous_clips_padded_with_the_last_frame() -> None:
    lengths = [5, 20, 14]
    episodes = []
    for e, length in enumerate(lengths):
        frames = np.zeros((length, 64, 64, 3), np.uint8)
        frames[..., 0] = np.arange(length)[:, None, None]  # time step
        frames[..., 1] = e  # episode id
        episodes.append((frames, np.ones(length, np.int64)))
    bank = EpisodeBank(Trajectories.from_episodes(episodes, [0, 1, 0]), torch.device("cpu"))
    rng = torch.Generator().manual_seed(0)
    ep = bank.episodes(64, rng)
    clips = bank.clips(ep, 13, rng)  # (B, 3, T, 64, 64)
    assert clips.shape == (64, 3, 13, 64, 64)
    values = ((clips[:, :, :, 0, 0] + 1) * 127.5).round().long()  # (B, 3, T)
    for i, e in enumerate(ep.tolist()):
        t, who = values[i, 0], values[i, 1]
        assert (who == e).all()
        expected = torch.clamp(t[0] + torch.arange(13), max=lengths[e] - 1)
        assert torch.equal(t, expected) and t[0] <= max(lengths[e] - 13, 0)
    frames = bank.frames_at(ep, rng)
    steps = ((frames[:, 0, 0, 0] + 1) * 127.5).round().long()
    assert (steps < torch.as_tensor(lengths)[ep]).all()
    assert set(ep.tolist()) == {0, 1, 2}


def test_non_finite_training_raises_divergence_error(trajs: Trajectories) -> None:
    model = build(max_retries=1)
    with torch.no_grad():
        next(model.generator.parameters()).fill_(float("nan"))
    with pytest.raises(DivergenceError):
        model.fit(trajs, steps=4, batch_size=2)


def test_memory_counts_what_is_kept_between_tasks() -> None:
    """The one rule for every generator: generator, its EMA copy and the critics (as the WGAN-GP counts)."""
    model = build()

    def size(m: torch.nn.Module) -> int:
        n = sum(t.numel() * 4 for t in [*m.parameters(), *m.buffers()])
        n -= sum(4 for name, _ in m.named_buffers() if name.endswith("num_batches_tracked"))
        return n + sum(8 for name, _ in m.named_buffers() if name.endswith("num_batches_tracked"))

    gen = size(model.generator)
    assert model.memory_bytes() == 2 * gen + size(model.image_critic) + size(model.video_critic)
    assert gen > 0


def test_the_ema_generator_stays_out_of_every_graph(trajs: Trajectories) -> None:
    model = build()
    out = model.fit(trajs, steps=10, batch_size=2)  # a generator (and EMA) update every n_critic-th step
    assert out["generator_updates"] == 10 // model.cfg.n_critic > 1  # recorded beside the critic's updates
    params = list(model.generator_ema.parameters())
    assert all(p.grad_fn is None and not p.requires_grad and p.is_leaf for p in params)


def test_task_bias_draws_each_tasks_mean_frame_from_the_first_step(trajs: Trajectories) -> None:
    model = build(task_bias=True)
    model.fit(trajs, steps=1, batch_size=2)
    frame_task = trajs.frame_task()
    for task in (0, 1):
        got = model.sample(6, task).reshape(-1, 3).mean(0)
        want = trajs.frames[frame_task == task].reshape(-1, 3).mean(0)
        assert np.abs(got - want).max() < 25, (task, got, want)
    assert build().generator.task_bias is None


def test_task_bias_modes_start_clips_from_several_scenes_of_a_task(trajs: Trajectories) -> None:
    spread = {}
    for modes in (1, 2):
        model = build(task_bias=True, task_bias_modes=modes)
        model.fit(trajs, steps=1, batch_size=2)  # the weights know nothing yet: the bias images decide the frames
        x = model.sample(24, 0).astype(float)
        spread[modes] = np.abs(x[:, None] - x[None]).mean()
        clips = model.sample_trajectories(6, 0, [4] * 6)
        assert all(np.abs(c.astype(float) - c[:1]).mean() < 1.0 for c in clips)  # one bias image a clip, every step
    assert spread[2] > 2 * spread[1], spread  # two group means apart, against one mean frame for every clip



def test_episode_bank_gathers_whole_episodes_at_evenly_spaced_frames() -> None:
    lengths = [5, 20, 14]
    episodes = []
    for length in lengths:
        frames = np.zeros((length, 64, 64, 3), np.uint8)
        frames[..., 0] = np.arange(length)[:, None, None]  # time step
        episodes.append((frames, np.ones(length, np.int64)))
    bank = EpisodeBank(Trajectories.from_episodes(episodes, [0, 1, 0]), torch.device("cpu"))
    ep = torch.arange(3)
    clips = bank.clips(ep, 13, torch.Generator().manual_seed(0), span="whole")
    steps = ((clips[:, 0, :, 0, 0] + 1) * 127.5).round().long()  # (B, T)
    for e, length in enumerate(lengths):
        want = np.round(np.arange(13) * (length - 1) / 12).astype(np.int64)
        assert steps[e].tolist() == want.tolist()  # first frame to last, evenly spaced, whatever the length
        assert steps[e, 0] == 0 and steps[e, -1] == length - 1


def test_whole_span_options_are_validated() -> None:
    with pytest.raises(ValueError, match="clip_span"):
        build(clip_span="strided")
    with pytest.raises(ValueError, match="task_bias_phases"):
        build(task_bias=True, task_bias_phases=True)  # phases of contiguous clips mean nothing
    with pytest.raises(ValueError, match="task_bias_phases"):
        build(clip_span="whole", task_bias_phases=True)  # a bias video needs the task bias
    whole = TRAJECTORY_GENERATORS.build("mocogan_whole", num_tasks=2, seed=0, **TINY, task_bias=True)
    assert (whole.cfg.clip_span, whole.cfg.task_bias_phases) == ("whole", True)  # a bias video wherever it can be
    assert TRAJECTORY_GENERATORS.build("mocogan_whole", num_tasks=2, seed=0, **TINY).cfg.task_bias_phases is False
    assert build(task_bias=True).cfg.task_bias_phases is False
    assert build(task_bias=True, clip_span="whole").cfg == whole.cfg  # the name is the setting


def _column(frames: np.ndarray) -> np.ndarray:
    """(L, 64, 64, 3) -> (L,) each frame's red centroid column, over what is brighter than its dimmest column."""
    red = frames[..., 0].astype(float).sum(1)  # (L, 64)
    red -= red.min(1, keepdims=True)
    return (red * np.arange(64)).sum(1) / red.sum(1)


@pytest.mark.parametrize("name, moves", [("mocogan", False), ("mocogan_whole", True)])
def test_a_bias_video_draws_the_tasks_motion_from_the_first_step(trajs: Trajectories, name: str, moves: bool) -> None:
    """The squares slide 19 to 29 columns over an episode: with a bias video the untrained generator's trajectories
    slide with them at any requested length; with one bias image a clip (MoCoGAN's clips) they stand still."""
    model = TRAJECTORY_GENERATORS.build(name, num_tasks=2, seed=0, **TINY, task_bias=True)
    model.fit(trajs, steps=1, batch_size=2)  # the weights know nothing yet: the bias decides the frames
    for length in (8, 40):
        for clip in model.sample_trajectories(4, 0, [length] * 4):
            column = _column(clip)
            if moves:
                assert 14 <= column[-1] - column[0] <= 34 and (np.diff(column) >= -1).all(), column
            else:
                assert abs(column[-1] - column[0]) <= 2, column


def test_spread_interpolates_latents_between_the_steps_of_a_clip() -> None:
    from crilx.models.mocogan import _spread

    z = torch.arange(4.0)[None, :, None].repeat(2, 1, 3) + torch.tensor([0.0, 10.0])[:, None, None]  # (2, 4, 3)
    flat, phase = _spread(z, np.array([7, 1]))
    assert flat.shape == (8, 3) and phase.tolist() == [0.0, 0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 0.0]
    assert flat[:7, 0].tolist() == [0.0, 0.5, 1.0, 1.5, 2.0, 2.5, 3.0] and flat[7, 0] == 10.0
