"""The shared fit loop and progress bars: one line per phase when stderr is not a terminal, a summary per fit."""

from __future__ import annotations

import io
import sys

import torch

from crilx.train.fit_loop import FitLoop
from crilx.train.guard import DivergenceGuard
from crilx.train.progress import PhaseLine, progress_bar


class _Terminal(io.StringIO):
    def isatty(self) -> bool:
        return True


def test_without_a_terminal_a_phase_writes_one_line(capsys):
    bar = progress_bar(range(300), "phase", True)
    assert isinstance(bar, PhaseLine)
    for i in bar:
        if i % 50 == 0:
            bar.set_postfix(loss=f"{i:.3g}")
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("phase: 300 steps in ") and "loss=250" in err


def test_an_early_stop_says_how_far_it_got(capsys):
    try:
        for i in progress_bar(range(10), "broken", True):
            if i == 3:
                raise RuntimeError
    except RuntimeError:
        pass
    assert capsys.readouterr().err.startswith("broken: 3/10 steps")


def test_on_a_terminal_a_live_bar_and_disabled_means_silent(monkeypatch):
    monkeypatch.setattr(sys, "stderr", _Terminal())
    live = progress_bar(range(3), "tty", True)
    assert not isinstance(live, PhaseLine) and not live.disable
    off = progress_bar(range(3), "off", False)
    assert not isinstance(off, PhaseLine) and list(off) == [0, 1, 2]


def test_fit_loop_runs_steps_logs_and_summarises():
    model = torch.nn.Linear(2, 1)
    opt = torch.optim.SGD(model.parameters(), 0.1)
    loop = FitLoop(DivergenceGuard("toy", [model], [opt]), log_every=10)
    logs: list[dict] = []

    def step(i: int):
        loss = model(torch.ones(4, 2)).pow(2).mean()
        if not loop.update(loss, opt):
            return None
        return {"loss": loss.detach()}

    summary = loop.run(step, 25, 4, progress=False, log=logs.append)
    assert summary["steps"] == 25 and summary["recoveries"] == 0 and summary["seconds"] >= 0
    assert [r["step"] for r in logs] == [10, 20]
    assert summary["loss"] < 1e-3  # the step really trained the model
