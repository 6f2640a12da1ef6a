"""A run folder is run by one process at a time; a second one is refused in one line and touches nothing."""

from __future__ import annotations

import os
import subprocess
import sys

import pytest

from conftest import TINY
from crilx.runlock import LOCK_NAME, RunInUseError, holding


def test_a_second_holder_is_refused_and_the_lock_is_free_again_after(tmp_path):
    with holding(tmp_path / "run"):
        child = subprocess.run(
            [sys.executable, "-c", "from pathlib import Path; from crilx.runlock import holding\n"
             f"with holding(Path({str(tmp_path / 'run')!r})): pass"], capture_output=True, text=True, timeout=60)
        assert child.returncode != 0 and "RunInUseError" in child.stderr
        assert f"pid {os.getpid()}" in child.stderr  # the message names the holder
    with holding(tmp_path / "run"):  # released when the block ends
        pass
    assert (tmp_path / "run" / LOCK_NAME).exists()


def test_a_killed_holder_leaves_no_stale_lock(tmp_path):
    holder = subprocess.Popen(
        [sys.executable, "-c", "import sys, time; from pathlib import Path; from crilx.runlock import holding\n"
         f"with holding(Path({str(tmp_path / 'run')!r})):\n    print('held', flush=True); time.sleep(600)"],
        stdout=subprocess.PIPE, text=True)
    assert holder.stdout.readline().strip() == "held"
    with pytest.raises(RunInUseError, match="being run by another process"):
        with holding(tmp_path / "run"):
            pass
    holder.kill()
    holder.wait()
    with holding(tmp_path / "run"):  # the kernel dropped the dead holder's lock
        pass


def test_the_cli_refuses_a_run_folder_in_use_with_one_line(tmp_path):
    run_dir = tmp_path / "out" / "smoke" / "finetune" / "seed=0"
    holders = run_dir / ".hydra"  # where Hydra's record of the command used to go, overwritten by every command
    holders.mkdir(parents=True)
    (holders / "overrides.yaml").write_text("- seed=0\n")
    with holding(run_dir):
        r = subprocess.run([sys.executable, "-m", "crilx.cli.train", "+method=finetune", *TINY,
                            f"out_root={tmp_path / 'out'}", f"data.root={tmp_path / 'data'}"],
                           capture_output=True, text=True, timeout=300, env={**os.environ, "WANDB_MODE": "offline"})
    assert r.returncode == 2
    line = r.stderr.strip().splitlines()[-1]
    assert line.startswith("crilx: error:") and "being run by another process" in line
    # nothing of the run's own: Hydra records its config and log before the run starts
    assert {p.name for p in run_dir.iterdir()} <= {LOCK_NAME, ".hydra", "train.log"}
    assert (holders / "overrides.yaml").read_text() == "- seed=0\n"  # the holder's record is left as it was
    own = [p for p in holders.iterdir() if p.is_dir()]
    assert len(own) == 1 and (own[0] / "overrides.yaml").exists()  # the refused command wrote its own beside it
