"""Fits made once: a model fit whose every input is the same as an earlier one's is loaded, not computed again.

Why: the methods of a sweep share a prefix. On the first task every sequential method trains the same policy, from
the same initial weights, on the same demonstrations, with the same random stream (no replay exists yet), and cril
and cril_vae fit the same predictor on them; an ablation that changes one setting repeats every fit that setting
does not reach. On the quick preset that repeated work is about a fifth of the sweep.

A fit is named by a digest of everything it can read: the trainable part itself (every attribute, walked
recursively: settings, weights, optimiser moments, its random stream, its divergence guard's rollback copy), the
fit's inputs (the data, steps, batch size), the crilx source, the torch and NumPy versions, the CPU (its model and
every instruction-set flag: another kind of CPU gives other floating-point results) and torch's thread count.
Identical inputs on the same code and machine give identical outputs, so a hit changes no figure: the part is
left exactly as the fit would have left it (weights, optimiser, random stream, guard), and what the fit
returned is returned again. The process-wide random streams (torch, NumPy, Python) are handled the same way:
a fit that drew from them is a hit only from the same global state, and leaves the state it left; a fit that
did not draw from them leaves them alone.

Entries are written atomically (temp file, then rename) under one folder (`fit_cache`, by default
`${out_root}/.fit_cache`), so runs of a sweep running side by side share them. A run that needs a fit another
run is making waits for it (a lock per entry, which the kernel drops however its holder ends) rather than making
it too: the wait is never longer than the fit. Nothing is ever evicted: delete the folder to reclaim the space.
"""

from __future__ import annotations

import contextlib
import dataclasses
import enum
import fcntl
import functools
import hashlib
import io
import logging
import os
import time
import types
import weakref
from collections.abc import Callable, Iterator, Mapping
from pathlib import Path
from typing import Any, TypeVar

import numpy as np
import torch
from omegaconf import DictConfig, ListConfig, OmegaConf

from crilx import machine
from crilx.io import atomic_write_bytes
from crilx.workspace import GlobalRng

log = logging.getLogger(__name__)

R = TypeVar("R")
FORMAT = 1  # bump when an entry's layout changes


class Unhashable(TypeError):
    """An attribute whose value cannot be named by its contents: the fit is computed and not stored."""


def digest(*objs: Any) -> str:
    """sha256 over the contents of `objs` (numbers, strings, arrays, tensors, dataclasses, modules, any object's
    attributes), blind to where they live in memory: the same contents in another process give the same digest."""
    h = hashlib.sha256()
    _Walker(h).walk(objs)
    return h.hexdigest()


class _Walker:
    def __init__(self, h: Any) -> None:
        self.h = h
        self.seen: dict[int, int] = {}  # id -> visit index: a shared object is named by where it was first met
        self.keep: list[Any] = []  # what `seen` holds ids of, alive until the walk ends

    def put(self, *parts: Any) -> None:
        for p in parts:
            self.h.update(p if isinstance(p, bytes) else repr(p).encode())
            self.h.update(b"\x00")

    def walk(self, o: Any) -> None:
        if o is None or isinstance(o, (bool, int, float, complex, str, bytes)):
            self.put(type(o).__name__, o)
            return
        if isinstance(o, enum.Enum):
            self.put("enum", type(o).__qualname__, o.name)
            return
        if isinstance(o, (torch.device, torch.dtype, torch.memory_format, np.dtype)):
            self.put(type(o).__name__, str(o))
            return
        if isinstance(o, tuple):  # a value: two equal tuples are the same input whether or not they are one object
            self.put("tuple", len(o))
            for v in o:
                self.walk(v)
            return
        if id(o) in self.seen:
            self.put("ref", self.seen[id(o)])
            return
        self.seen[id(o)] = len(self.seen)
        self.keep.append(o)
        if isinstance(o, torch.Tensor):
            t = o.detach()
            self.put("tensor", t.dtype, tuple(t.shape), t.stride(), t.device.type, t.requires_grad)
            flat = t.cpu().contiguous().reshape(-1)
            self.put(flat.view(torch.uint8).numpy().tobytes() if flat.numel() else b"")
        elif isinstance(o, np.ndarray):
            self.put("ndarray", o.dtype.str, o.shape, np.ascontiguousarray(o).tobytes())
        elif isinstance(o, np.generic):
            self.put("np", o.dtype.str, o.tobytes())
        elif isinstance(o, torch.Generator):
            self.put("generator", o.device.type)
            self.walk(o.get_state())
        elif isinstance(o, np.random.Generator):
            self.put("np.Generator")
            self.walk(o.bit_generator.state)
        elif isinstance(o, weakref.ref):  # a GRU's references to its own weights: named by what they point at
            self.put("weakref")
            self.walk(o())
        elif isinstance(o, (DictConfig, ListConfig)):
            self.put("omegaconf")
            self.walk(OmegaConf.to_container(o, resolve=True))
        elif isinstance(o, list):
            self.put("list", len(o))
            for v in o:
                self.walk(v)
        elif isinstance(o, (set, frozenset)):
            self.put(type(o).__name__, sorted(repr(v) for v in o))
        elif isinstance(o, Mapping):  # in key order: a loaded optimiser's groups hold their keys in another order
            self.put(type(o).__name__, len(o))
            for k, v in sorted(o.items(), key=lambda kv: (type(kv[0]).__name__, repr(kv[0]))):
                self.walk(k)
                self.walk(v)
        elif isinstance(o, functools.partial):
            self.put("partial")
            self.walk((o.func, o.args, o.keywords))
        elif hasattr(o, "__self__") and hasattr(o, "__func__"):  # a bound method: its function and its object
            self.put("method", o.__func__.__module__, o.__func__.__qualname__)
            self.walk(o.__self__)
        elif callable(o) and hasattr(o, "__qualname__") and not hasattr(o, "__dict__") or isinstance(o, type):
            self.put("callable", getattr(o, "__module__", ""), o.__qualname__)
        elif dataclasses.is_dataclass(o):
            self.put("dataclass", type(o).__module__, type(o).__qualname__)
            for f in dataclasses.fields(o):
                self.put(f.name)
                self.walk(getattr(o, f.name))
        elif hasattr(o, "__dict__") or hasattr(type(o), "__slots__"):
            self.put("object", type(o).__module__, type(o).__qualname__)
            if callable(o) and hasattr(o, "__code__"):  # a function or lambda: its code, defaults and closure
                self.put(repr(_code(o.__code__)))
                self.walk((o.__defaults__, [c.cell_contents for c in (o.__closure__ or ())]))
            attrs = dict(getattr(o, "__dict__", {}))
            for name in getattr(type(o), "__slots__", ()):
                if hasattr(o, name):
                    attrs[name] = getattr(o, name)
            for k in sorted(attrs):
                self.put(k)
                self.walk(attrs[k])
        else:
            raise Unhashable(f"cannot name a {type(o).__module__}.{type(o).__qualname__} by its contents")


def _code(c: types.CodeType) -> tuple:
    """A function's bytecode and constants, nested functions' too, without the addresses their reprs carry."""
    return c.co_code, tuple(_code(k) if isinstance(k, types.CodeType) else repr(k) for k in c.co_consts)


@functools.cache
def _salt() -> str:
    """What a fit's outputs depend on besides its inputs: the code, the libraries and the CPU."""
    src = Path(__file__).resolve().parents[1]
    code = hashlib.sha256()
    for p in sorted(src.rglob("*.py")):
        code.update(str(p.relative_to(src)).encode())
        code.update(p.read_bytes())
    model, flags = machine._cpuinfo(machine.CPUINFO)
    return digest(FORMAT, code.hexdigest(), torch.__version__, np.__version__, model, sorted(flags))


_salt()  # at import, with the rest of the code: a source file edited under a running process does not rename its fits


def _same(a: Any, b: Any) -> bool:
    return digest(a) == digest(b)


class FitCache:
    """`once(part, inputs, fit)`: fit's result, computed or loaded (module docstring). root None: always computed."""

    def __init__(self, root: str | Path | None) -> None:
        self.root = None if root in (None, "") else Path(str(root)).expanduser()
        self.hits = 0
        self.misses = 0

    def key(self, part: Any, inputs: Any) -> str | None:
        """The entry's name, or None where some attribute cannot be named by its contents."""
        try:
            return digest(_salt(), torch.get_num_threads(), part, inputs)
        except Unhashable as e:
            log.info("fit not cached: %s", e)
            return None

    def once(self, part: Any, inputs: Any, fit: Callable[[], R], name: str = "fit") -> tuple[R, bool]:
        """(what `fit()` returns, whether it was loaded). `part`: the trainable part the fit changes (its
        `state_dict`, divergence guard, fit loop and modules' modes are restored in place on a hit, exactly as the
        fit leaves them); `inputs`: what else the fit reads (its data, steps, batch size). The result must
        pickle."""
        key = self.key(part, inputs) if self.root is not None else None
        if key is None:
            return fit(), False
        path = self.root / key[:2] / f"{key}.pt"
        with _exclusive(path.with_suffix(".lock"), name):
            entry = self._read(path)
            rng = GlobalRng()  # the process-wide streams, as a checkpoint keeps them
            if entry is not None and (entry["rng_before"] is None or _same(entry["rng_before"], rng.state_dict())):
                load_fit_state(part, entry["state"])
                if entry["rng_after"] is not None:
                    rng.load_state_dict(entry["rng_after"])
                self.hits += 1
                log.info("%s loaded from the fit cache (%s, made in %.0f s)", name, key[:12], entry["seconds"])
                return entry["result"], True
            before = rng.state_dict()
            t0 = time.perf_counter()
            result = fit()
            seconds = time.perf_counter() - t0
            after = rng.state_dict()
            drew = not _same(before, after)
            entry = {"format": FORMAT, "name": name, "seconds": seconds, "result": result, "state": fit_state(part),
                     "rng_before": before if drew else None, "rng_after": after if drew else None}
            buf = io.BytesIO()
            torch.save(entry, buf)
            atomic_write_bytes(path, buf.getvalue())
            self.misses += 1
            return result, False

    @staticmethod
    def _read(path: Path) -> dict[str, Any] | None:
        try:
            data = path.read_bytes()
        except OSError:
            return None
        try:
            entry = torch.load(io.BytesIO(data), weights_only=False)
        except Exception as e:  # a damaged entry is recomputed and replaced, never trusted
            log.warning("fit cache entry %s is unreadable (%s); computing the fit again", path, e)
            return None
        return entry if isinstance(entry, dict) and entry.get("format") == FORMAT else None


@contextlib.contextmanager
def _exclusive(lock: Path, name: str) -> Iterator[None]:
    """Hold `lock` (flock: the kernel drops it however its holder dies) for the block, waiting while another process
    holds it: that process is making the same fit, and loading its entry costs less than making it again."""
    lock.parent.mkdir(parents=True, exist_ok=True)
    fd = os.open(lock, os.O_RDWR | os.O_CREAT, 0o644)
    try:
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            log.info("%s: another run is making the same fit; waiting for it", name)
            fcntl.flock(fd, fcntl.LOCK_EX)
        yield
    finally:
        os.close(fd)


_REFERENCES = ("guard", "modules", "optimizers")  # what a guard or loop points at: restored through the part


def _own(o: Any) -> dict[str, Any]:
    """An object's plain attributes, without its references to the part's networks and optimisers."""
    return {k: v for k, v in vars(o).items() if k not in _REFERENCES}


def fit_state(part: Any) -> dict[str, Any]:
    """All a fit changes in a part: its `state_dict` (what a resumed run continues from), and what resume leaves
    to chance because it matters only after a rollback or in the next fit's name: the divergence guard's counters and
    rollback copy, the fit loop's step, each network's train/eval mode."""
    out: dict[str, Any] = {"state": part.state_dict()}
    if hasattr(part, "guard"):
        out["guard"] = _own(part.guard)
    if hasattr(part, "loop"):
        out["loop"] = _own(part.loop)
    out["modes"] = {k: [m.training for m in v.modules()] for k, v in vars(part).items()
                    if isinstance(v, torch.nn.Module)}
    return out


def load_fit_state(part: Any, state: Mapping[str, Any]) -> None:
    """The inverse of `fit_state`, in place: every outside reference to the part's networks stays valid."""
    part.load_state_dict(state["state"])
    for attr in ("guard", "loop"):
        if attr in state:
            for k, v in state[attr].items():
                setattr(getattr(part, attr), k, v)
    for k, modes in state["modes"].items():
        for m, training in zip(getattr(part, k).modules(), modes, strict=True):
            m.training = training
