"""The next-frame predictor: interface, open-loop diagnostics, resumption, and that it learns a moving square."""

import copy

import numpy as np
import pytest
import torch

from crilx.frames import to_tensor
from crilx.models import PREDICTORS
from crilx.models.predictor import gradient_difference, motion_weighted_mse, net_moves, still_mask_loss
from crilx.trajectories import Trajectories

torch.set_num_threads(1)
CPU = torch.device("cpu")
STEP = 32  # pixels the square moves per action: a 2x2 grid of places


NAMES = ("encdec", "unet")  # the paper's predictor and its U-Net form


def _build(seed: int = 0, name: str = "encdec", **extra):
    return PREDICTORS.build(name, num_tasks=2, num_actions=7, device=CPU, seed=seed, base_channels=8, **extra)


def _square(x: int, y: int) -> np.ndarray:
    frame = np.zeros((64, 64, 3), np.uint8)
    frame[y : y + STEP, x : x + STEP] = 255
    return frame


def _moving_square(episodes: int, length: int, seed: int) -> Trajectories:
    """A white square on black; actions 1/2 move it +-x, 3/4 +-y by STEP pixels, the rest leave it still."""
    rng = np.random.default_rng(seed)
    moves = {1: (STEP, 0), 2: (-STEP, 0), 3: (0, STEP), 4: (0, -STEP)}
    eps = []
    for _ in range(episodes):
        x, y = STEP * rng.integers(0, 2, 2)
        frames, actions = [], []
        for _ in range(length):
            a = int(rng.integers(0, 7))
            frames.append(_square(x, y))
            actions.append(a)
            dx, dy = moves.get(a, (0, 0))
            x, y = int(np.clip(x + dx, 0, STEP)), int(np.clip(y + dy, 0, STEP))
        eps.append((np.stack(frames), np.asarray(actions)))
    return Trajectories.from_episodes(eps, [i % 2 for i in range(episodes)])


def test_registered():
    assert set(NAMES) <= set(PREDICTORS.names())


@pytest.mark.parametrize("name", NAMES)
def test_fit_step_and_open_loop_shapes(name):
    pred = _build(name=name)
    trajs = _moving_square(4, 8, seed=0)
    summary = pred.fit(trajs, steps=3, batch_size=8)
    assert np.isfinite(summary["mse"]) and summary["samples_per_s"] > 0
    x = to_tensor(trajs.frames[:5], CPU)
    out = pred.step(x, torch.arange(5) % 7, torch.zeros(5, dtype=torch.long))
    assert out.shape == (5, 3, 64, 64) and out.dtype == torch.float32
    assert out.min() >= -1 and out.max() <= 1
    err = pred.open_loop_error(trajs, horizons=(1, 5, 20))
    assert set(err) == {f"{k}@{h}" for k in ("mse", "psnr", "copy_mse", "episodes") for h in (1, 5, 20)}
    assert err["episodes@1"] == 4 and err["episodes@5"] == 4 and err["episodes@20"] == 0
    assert np.isnan(err["mse@20"]) and 0 <= err["mse@1"] <= 1 and np.isfinite(err["psnr@5"])
    assert pred.memory_bytes() > 0


@pytest.mark.parametrize("name", NAMES)
def test_untrained_predictor_copies_its_input(name):
    """The residual form starts as the identity: its open-loop error is the copy baseline's. The first move of these
    episodes leaves the frame as it was (copy error exactly 0), so the bound there is absolute: encdec's small start
    draws 2e-13 to 6e-13 of float32 rounding (AMD EPYC), which a relative bound around 0 would judge by the CPU's
    arithmetic; a start that is not the identity changes pixels by 1e-3 or more, orders of magnitude above it."""
    err = _build(name=name).open_loop_error(_moving_square(3, 6, seed=1), horizons=(1, 3))
    assert err["mse@1"] == pytest.approx(err["copy_mse@1"], rel=0.05, abs=1e-8)
    assert err["mse@3"] == pytest.approx(err["copy_mse@3"], rel=0.05)


@pytest.mark.parametrize("name", NAMES)
def test_learns_the_moving_square(name):
    """300 steps: at 120 encdec's ratio spread 0.51-0.85 over six model seeds (two above the bound), at 300 it is
    0.500-0.503; the same predictor blind to the actions stays at 1.05-1.18 (AMD EPYC with AVX-512)."""
    train, held_out = _moving_square(24, 12, seed=2), _moving_square(6, 12, seed=3)
    pred = _build(name=name, lr=2e-3)
    pred.fit(train, steps=300, batch_size=16)
    err = pred.open_loop_error(held_out, horizons=(1,))
    assert err["mse@1"] < 0.65 * err["copy_mse@1"], err


@pytest.mark.parametrize("name", NAMES)
def test_state_dict_resumes_exactly(name):
    data = _moving_square(4, 8, seed=0)
    straight = _build(name=name)
    straight.fit(data, steps=4, batch_size=8)
    expected = straight.fit(data, steps=4, batch_size=8)
    first = _build(name=name)
    first.fit(data, steps=4, batch_size=8)
    resumed = _build(seed=9, name=name)
    resumed.load_state_dict(copy.deepcopy(first.state_dict()))
    got = resumed.fit(data, steps=4, batch_size=8)
    assert got["mse"] == expected["mse"]
    assert _build().fit(data, steps=4, batch_size=8)["mse"] != _build(seed=1).fit(data, steps=4, batch_size=8)["mse"]


def test_rejects_data_without_transitions():
    single_frames = Trajectories.from_episodes([(np.zeros((1, 64, 64, 3), np.uint8), np.zeros(1))] * 2, 0)
    with pytest.raises(ValueError, match="at least one transition"):
        _build().fit(single_frames, steps=1, batch_size=4)


def test_fit_reads_each_stored_frame_once_and_gathers_batches_by_index():
    """Fitting copies no frame: a replay's frames are held once however many transitions point into them."""
    trajs = _moving_square(3, 6, seed=4)
    pred = _build()
    seen = []
    real_step = pred._train_step

    def spy(data, starts, batch_size, step):
        seen.append(data)
        return real_step(data, starts, batch_size, step)

    pred._train_step = spy
    pred.fit(trajs, steps=2, batch_size=4)
    data = seen[0]
    assert data.frames.data_ptr() == torch.from_numpy(trajs.frames).data_ptr()  # the stored array, not a copy
    assert len(data.src) == 3 * 5 and torch.equal(data.frames[data.src + 1][0], torch.from_numpy(trajs.frames[1]))


def test_input_noise_is_seen_in_training_only():
    data = _moving_square(4, 8, seed=0)
    clean, noisy = _build(), _build(input_noise=0.3)
    a, b = clean.fit(data, steps=3, batch_size=8), noisy.fit(data, steps=3, batch_size=8)
    assert np.isfinite(b["mse"]) and a["mse"] != b["mse"]  # the noisy inputs are what it learned from
    frames = torch.zeros(2, 3, 64, 64)
    step = noisy.step(frames, torch.ones(2, dtype=torch.long), torch.zeros(2, dtype=torch.long))
    assert torch.equal(step, noisy.step(frames, torch.ones(2, dtype=torch.long), torch.zeros(2, dtype=torch.long)))


def test_rollout_steps_trains_on_chained_runs_only():
    trajs = _moving_square(4, 8, seed=0)
    s, d, _ = trajs.transitions()
    chained = np.r_[s[1:] == d[:-1], False]
    pred = _build(rollout_steps=3)
    starts = pred._sequence_starts(chained).numpy()
    for j in starts:  # every run of 3 stays inside one episode
        assert chained[j] and chained[j + 1]
    assert len(starts) == 4 * (7 - 2)  # 7 transitions an episode, runs of 3 start at 5 of them
    out = pred.fit(trajs, steps=3, batch_size=8)
    assert np.isfinite(out["mse"])
    short = _moving_square(4, 3, seed=0)  # 2 transitions an episode: no run of 3
    with pytest.raises(ValueError, match="no run of 3"):
        pred.fit(short, steps=1, batch_size=8)
    with pytest.raises(ValueError, match="at least 1"):
        _build(rollout_steps=0)


def test_unet_decoder_reads_the_encoder_levels():
    """The skips carry the frame: the U-Net's output depends on the encoder's 32x32 level, the paper's does not
    have one to depend on, and a decoder built with skips refuses to run without them."""
    torch.manual_seed(0)
    unet, paper = _build(name="unet").net, _build().net
    assert unet.skips and not paper.skips
    with torch.no_grad():  # it starts as the identity (a zero last layer); give that layer weights
        torch.nn.init.normal_(unet.decoder.net[-1].weight, 0.0, 0.02)
    frames = torch.rand(2, 3, 64, 64) * 2 - 1
    levels = unet.encoder[0].levels(frames)
    assert [lv.shape[-1] for lv in levels] == [32, 16, 8, 4]
    assert torch.equal(levels[-1], unet.encoder[0](frames))
    code = torch.randn(2, unet.decoder.in_dim)
    skips = levels[::-1]
    changed = [*skips[:-1], torch.zeros_like(skips[-1])]
    assert not torch.allclose(unet.decoder(code, skips), unet.decoder(code, changed))
    with pytest.raises(ValueError, match="skip connections"):
        unet.decoder(code)
    assert sum(p.numel() for p in unet.parameters()) > sum(p.numel() for p in paper.parameters())


def test_encdec_with_skips_is_the_unet_and_the_unet_keeps_its_skips():
    """`budget.predictor_skips` gives the paper's predictor the U-Net's skips: the same net, weight for weight, and
    the same training; the unet option cannot be built without them."""
    unet, skipped = _build(name="unet"), _build(skips=True)
    assert skipped.net.skips and skipped.name == "encdec"
    a, b = unet.net.state_dict(), skipped.net.state_dict()
    assert a.keys() == b.keys() and all(torch.equal(a[k], b[k]) for k in a)
    data = _moving_square(4, 6, seed=0)
    unet.fit(data, steps=2, batch_size=4)
    skipped.fit(data, steps=2, batch_size=4)
    a, b = unet.net.state_dict(), skipped.net.state_dict()
    assert all(torch.equal(a[k], b[k]) for k in a)
    assert not _build(skips=False).net.skips and not _build().net.skips
    with pytest.raises(ValueError, match="always has its skip connections"):
        _build(name="unet", skips=False)


def _fixed_dot(episodes: int, length: int, seed: int) -> Trajectories:
    """The moving square with a still grey dot in a corner it never covers: what does not move in a scene."""
    trajs = _moving_square(episodes, length, seed)
    frames = trajs.frames.copy()
    frames[:, 0:3, 61:64] = 128
    return Trajectories(frames, trajs.actions, trajs.episode_ends, trajs.task)


@pytest.mark.parametrize("name", NAMES)
def test_anchored_predictor_starts_halfway_to_the_first_frame_and_needs_it(name):
    """Untrained, the anchored predictor copies a rollout's first frame (the copy baseline), and elsewhere draws
    the input halfway back to the first frame: drift where nothing has learned to move shrinks from the start."""
    pred = _build(name=name, anchor=True)
    err = pred.open_loop_error(_moving_square(3, 6, seed=1), horizons=(1, 3))
    assert err["mse@1"] == pytest.approx(err["copy_mse@1"], rel=0.05)
    x = torch.rand(2, 3, 64, 64) * 2 - 1
    a, t = torch.ones(2, dtype=torch.long), torch.zeros(2, dtype=torch.long)
    with pytest.raises(ValueError, match="first frames"):
        pred.step(x, a, t)
    assert torch.allclose(pred.step(x, a, t, x), x, atol=0.05)  # encdec starts with a small change, unet none
    assert torch.allclose(pred.step(x, a, t, -x), torch.zeros_like(x), atol=0.05)
    with pytest.raises(ValueError, match="residual"):
        _build(name=name, anchor=True, residual=False)


def test_anchor_keeps_what_does_not_move_through_a_long_rollout():
    """Where a rollout's input drifts, the anchored predictor draws the first frame's still pixels back; the
    unanchored one carries the drift on. Both trained alike (chained runs, noisy inputs); the still dot is the judge.
    The ratio varies with the seed and the CPU's arithmetic: 0.28 to 0.65 over three seeds at 150 and 300 steps on
    an Intel Xeon (AVX-512), so the bound leaves room above the worst of them and still fails a useless anchor."""
    train = _fixed_dot(24, 12, seed=2)
    held = _fixed_dot(6, 12, seed=3)
    dot = (slice(0, 3), slice(61, 64))
    errors = {}
    for anchor in (False, True):
        pred = _build(name="unet", anchor=anchor, lr=2e-3, rollout_steps=3, input_noise=0.1)
        pred.fit(train, steps=150, batch_size=24)
        first = to_tensor(held.first_frames(), CPU)
        x = first + 0.3 * torch.randn(first.shape, generator=torch.Generator().manual_seed(0))  # a drifted input
        tasks = torch.as_tensor(held.task)
        for _ in range(10):
            x = pred.step(x.clamp(-1, 1), torch.zeros(len(x), dtype=torch.long), tasks, first)
        errors[anchor] = float((x - first)[:, :, dot[0], dot[1]].abs().mean())
    assert errors[True] < 0.75 * errors[False], errors


def test_still_mask_loss_targets_where_the_frame_is_the_first_one():
    first = torch.zeros(1, 3, 4, 4)
    target = first.clone()
    target[0, 1, 0, 0] = 0.5  # one channel of one pixel moved
    target[0, 2, 3, 3] = 0.05  # and one shaded by six grey levels: changed too
    right = torch.full((1, 1, 4, 4), 20.0)
    right[0, 0, 0, 0] = right[0, 0, 3, 3] = -20.0
    assert float(still_mask_loss(right, target, first)) < 1e-6
    assert float(still_mask_loss(-right, target, first)) > 10.0


def test_a_taught_anchor_mask_leaves_what_moves_to_the_change():
    """Trained alike, the anchored predictor whose mask is taught blends the first frame in where nothing has moved
    and not where the square has; left to the squared error, the mask tells the two apart far less."""
    train = _fixed_dot(24, 12, seed=2)
    held = _fixed_dot(6, 12, seed=3)
    src, dst, actions = held.transitions()
    first = to_tensor(held.frames[np.repeat(held.episode_starts, held.lengths)[src]], CPU)
    x, y = to_tensor(held.frames[src], CPU), to_tensor(held.frames[dst], CPU)
    moved = ((y - first).abs() > 0.1).any(1)
    masks = {}
    for weight in (0.0, 1.0):
        pred = _build(name="unet", anchor=True, anchor_mask_weight=weight, lr=2e-3, input_noise=0.1)
        pred.fit(train, steps=150, batch_size=24)
        pred.net.eval()
        with torch.no_grad():
            _, logits = pred.net.predict(x, torch.as_tensor(actions), torch.as_tensor(held.frame_task()[src]), first)
        mask = torch.sigmoid(logits)[:, 0]
        masks[weight] = (float(mask[moved].mean()), float(mask[~moved].mean()))
    gap = {w: still - on_moved for w, (on_moved, still) in masks.items()}
    assert gap[1.0] > 0.6 and gap[1.0] > gap[0.0] + 0.4, masks
    with pytest.raises(ValueError, match="anchor_mask_weight teaches the anchor's mask"):
        _build(anchor_mask_weight=1.0)
    with pytest.raises(ValueError, match="anchor_mask_weight must be 0 or more"):
        _build(anchor=True, anchor_mask_weight=-1.0)


def test_motion_weighted_mse_weighs_the_pixels_that_move():
    prev = torch.zeros(1, 3, 4, 4)
    target = prev.clone()
    target[0, :, 0, 0] = 1.0  # one of 16 pixels moves
    on_moved, on_still = target.clone(), target.clone()
    on_moved[0, :, 0, 0] += 0.5
    on_still[0, :, 3, 3] += 0.5
    assert motion_weighted_mse(on_moved, target, prev, 0.0) == pytest.approx((on_moved - target).pow(2).mean())
    assert motion_weighted_mse(on_moved, target, prev, 9.0) == pytest.approx(0.25 * 10 / (15 + 10))
    assert motion_weighted_mse(on_still, target, prev, 9.0) == pytest.approx(0.25 / (15 + 10))
    with pytest.raises(ValueError, match="motion_weight must be 0 or more"):
        _build(motion_weight=-1.0)


def _moving_dot(episodes: int, length: int, seed: int) -> Trajectories:
    """A 4x4 white dot moving 2 pixels a move over a fixed textured background: the few pixels that move are
    what a plain MSE can all but ignore."""
    background = np.random.default_rng(0).integers(40, 200, (64, 64, 3)).astype(np.uint8)
    rng = np.random.default_rng(seed)
    moves = {1: (2, 0), 2: (-2, 0), 3: (0, 2), 4: (0, -2)}
    eps = []
    for _ in range(episodes):
        x, y = rng.integers(8, 52, 2)
        frames, actions = [], []
        for _ in range(length):
            a = int(rng.integers(1, 5))
            f = background.copy()
            f[y : y + 4, x : x + 4] = 255
            frames.append(f)
            actions.append(a)
            x, y = int(np.clip(x + moves[a][0], 0, 60)), int(np.clip(y + moves[a][1], 0, 60))
        eps.append((np.stack(frames), np.asarray(actions)))
    return Trajectories.from_episodes(eps, [0] * episodes)


def test_motion_weight_learns_the_motion_that_a_plain_mse_copies_away():
    """Same data, seed and updates: the plain MSE ends near copying on the dot's pixels, the weighted one draws
    the move (one-step error on the moving pixels of held-out transitions). Over six model seeds the plain error is
    0.96-1.00 of copying and the weighted one 0.79-0.86 of the plain (AMD EPYC with AVX-512), so the bounds sit beyond
    both spreads; a weight that does nothing leaves the ratio at 1."""
    train, held = _moving_dot(24, 12, seed=2), _moving_dot(6, 12, seed=3)
    src, dst, actions = held.transitions()
    x, y = to_tensor(held.frames[src], CPU), to_tensor(held.frames[dst], CPU)
    moved = (y - x).abs().amax(1) > 0.1
    errors = {}
    for weight in (0.0, 20.0):
        pred = _build(lr=2e-3, motion_weight=weight)
        pred.fit(train, steps=100, batch_size=16)
        out = pred.step(x, torch.as_tensor(actions), torch.zeros(len(actions), dtype=torch.long))
        errors[weight] = float((out - y).pow(2).mean(1)[moved].mean())
    copy = float((x - y).pow(2).mean(1)[moved].mean())
    assert errors[0.0] > 0.85 * copy and errors[20.0] < 0.95 * errors[0.0], (errors, copy)


def test_gradient_difference_scores_edges_not_levels():
    """Zero for the target and for the target a level brighter (its edges are the same); above zero for the
    target blurred, whose edges are wider and weaker, and for the edge moved a pixel."""
    target = torch.full((1, 3, 16, 16), -1.0)
    target[..., :, 8:] = 1.0  # a vertical edge
    blurred = target.clone()
    blurred[..., :, 7:9] = 0.0
    moved = torch.roll(target, 1, dims=-1)
    assert gradient_difference(target, target) == 0
    assert gradient_difference(target + 0.1, target) == pytest.approx(0.0, abs=1e-12)
    assert gradient_difference(blurred, target) > 0 and gradient_difference(moved, target) > 0
    with pytest.raises(ValueError, match="gdl_weight must be 0 or more"):
        _build(gdl_weight=-1.0)


def test_gdl_weight_adds_the_gradient_term_to_the_training_loss():
    """Same data, seed and batches: with the term off the summary has no gradient figure; with it on the figure is
    there and above zero, and the first update (the same squared error before it) differs, so the term trains."""
    data = _moving_square(6, 6, seed=0)
    nets = {}
    for weight in (0.0, 1.0):
        pred = _build(gdl_weight=weight)
        summary = pred.fit(data, steps=1, batch_size=8)
        assert ("gdl" in summary) == (weight > 0)
        assert weight == 0 or summary["gdl"] > 0
        assert all(torch.isfinite(p).all() for p in pred.net.parameters())
        nets[weight] = pred.net
    assert not all(torch.equal(a, b) for a, b in zip(nets[0.0].parameters(), nets[1.0].parameters()))


def test_net_moves_sum_each_episodes_executed_moves_from_its_first_frame():
    frames = np.zeros((5, 64, 64, 3), np.uint8)
    trajs = Trajectories.from_episodes([(frames[:3], np.array([3, 3, 0])), (frames[:2], np.array([5, 2]))], [0, 1])
    assert net_moves(trajs).tolist() == [[0, 1, 0], [0, 2, 0], [0, 2, 0], [0, 0, 1], [-1, 0, 1]]


def _sliding_dot(episodes: int, length: int, seed: int) -> Trajectories:
    """A dot that moves one pixel a move over a fixed background: where it is after t moves is its start plus
    the net move, what a from_first predictor reads."""
    background = np.random.default_rng(0).integers(40, 200, (64, 64, 3)).astype(np.uint8)
    rng = np.random.default_rng(seed)
    eps = []
    for _ in range(episodes):
        x, y = (int(v) for v in rng.integers(20, 40, 2))
        frames, actions = [], []
        for _ in range(length):
            a = int(rng.choice([1, 3]))  # +x or +y
            f = background.copy()
            f[y : y + 6, x : x + 6] = 255
            frames.append(f)
            actions.append(a)
            x, y = (x + 1, y) if a == 1 else (x, y + 1)
        eps.append((np.stack(frames), np.asarray(actions)))
    return Trajectories.from_episodes(eps, [0] * episodes)


def test_from_first_predictor_draws_from_the_first_frame_and_the_net_move():
    """It reads the first frame and the net move, not the current frame; and where a fed-back predictor's rollout
    error grows with the horizon, its error at 12 moves stays at its error at 3 (both trained alike)."""
    pred = _build(name="unet", from_first=True)
    x, first = torch.rand(2, 3, 64, 64) * 2 - 1, torch.rand(2, 3, 64, 64) * 2 - 1
    a, t, moved = torch.ones(2, dtype=torch.long), torch.zeros(2, dtype=torch.long), torch.ones(2, 3)
    assert torch.equal(pred.step(x, a, t, first, moved), pred.step(-x, a, t, first, moved))  # the current frame is unread
    assert torch.allclose(pred.step(x, a, t, first, moved), first.clamp(-1, 1))  # the untrained U-Net copies the first frame
    with pytest.raises(ValueError, match="net moves"):
        pred.step(x, a, t, first)
    with pytest.raises(ValueError, match="anchor does not apply"):
        _build(from_first=True, anchor=True)
    train, held = _sliding_dot(32, 14, seed=2), _sliding_dot(8, 14, seed=3)
    errors = {}
    for from_first in (False, True):
        p = _build(name="unet", from_first=from_first, lr=2e-3)
        p.fit(train, steps=150, batch_size=16)
        err = p.open_loop_error(held, horizons=(3, 12))
        errors[from_first] = (err["mse@3"], err["mse@12"], err["copy_mse@12"])
    fed, drawn = errors[False], errors[True]
    # over six model seeds (AMD EPYC with AVX-512): fed 12/3 2.25-2.86, drawn 12/3 1.04-1.49, drawn/copy 0.50-0.55, drawn/fed 0.59-0.81
    # (at 300 steps the fed-back one learns the slide too and the last ratio passes 1, so not more steps)
    assert fed[1] > 1.8 * fed[0] and drawn[1] < 1.8 * drawn[0], errors  # the fed-back error compounds, the drawn one not
    assert drawn[1] < 0.7 * drawn[2] and drawn[1] < 0.95 * fed[1], errors  # it learned where the dot goes


def test_net_move_predictor_reads_the_current_frame_and_the_net_move():
    """Both change its prediction (a from_first predictor reads no current frame, a plain one no net move); it
    needs the net move, and from_first with it is refused."""
    pred = _build(name="unet", net_move=True)
    pred.fit(_sliding_dot(8, 6, seed=1), steps=3, batch_size=8)
    x, first = torch.rand(2, 3, 64, 64) * 2 - 1, torch.rand(2, 3, 64, 64) * 2 - 1
    a, t, moved = torch.ones(2, dtype=torch.long), torch.zeros(2, dtype=torch.long), torch.ones(2, 3)
    out = pred.step(x, a, t, first, moved)
    assert not torch.equal(out, pred.step(-x, a, t, first, moved))
    assert not torch.equal(out, pred.step(x, a, t, first, 3 * moved))
    assert torch.equal(out, pred.step(x, a, t, -first, moved)), "the first frame itself is not read"
    with pytest.raises(ValueError, match="net moves"):
        pred.step(x, a, t, first)
    with pytest.raises(ValueError, match="already reads the net move"):
        _build(from_first=True, net_move=True)


def test_weight_average_ends_each_fit_on_the_moving_average_of_its_weights():
    """With decay d, one update moves the average 1 - d of the way from the start to the updated weights; the raw
    net, trained the same way from the same seed, holds the updated weights the fit would end on without it."""
    trajs = _moving_square(4, 8, seed=0)
    raw, averaged = _build(seed=3), _build(seed=3, weight_average=0.5)
    start = [p.detach().clone() for p in raw.net.parameters()]
    raw.fit(trajs, steps=1, batch_size=8)
    averaged.fit(trajs, steps=1, batch_size=8)
    for s, updated, a in zip(start, raw.net.parameters(), averaged.net.parameters(), strict=True):
        torch.testing.assert_close(a.detach(), s + 0.5 * (updated.detach() - s))
    assert not all(torch.equal(a, r) for a, r in zip(averaged.net.parameters(), raw.net.parameters(), strict=True))
    with pytest.raises(ValueError, match="weight_average must lie in"):
        _build(weight_average=1.0)
