"""Typed config groups, component roles, and the pairing of methods with components, all checked before any work.

Every option of every config group composes under its own schema and builds; every method-component
pairing the validator accepts runs a smoke stage on the synthetic tasks, and every other pairing is
refused in one line that names the method's replay strategy and the component.
"""

from __future__ import annotations

import dataclasses
import inspect
import sys
from pathlib import Path

import pytest
import torch
from omegaconf import OmegaConf

from conftest import TINY, run_tiny, tiny_config
from crilx.cli import train as train_cli
from crilx.components import registries, role_groups
from crilx.config import CONF_DIR, GROUP_SCHEMAS, ConfigError, compose_config, group_options
from crilx.models.registry import FRAME_GENERATOR, PREDICTOR, ROLES, TRAJECTORY_GENERATOR
from crilx.replay import REPLAYS, build_replay
from crilx.replay.generative import build_part
from crilx.validate import validate

CPU = torch.device("cpu")
GROUPS = ("policy", "replay", "generator", "predictor", "task_sequence", "logger", "method")
# what the paper's methods are made of: replay strategy -> (generator options, predictor options); None: no such part
FITS = {
    "cril": ({"wgangp", "vae"}, {"encdec", "unet"}),
    "dgr": ({"wgangp", "vae"}, {None}),
    "tdgr": ({"mocogan", "mocogan_whole"}, {None}),
    "finetune": ({None}, {None}),
    "rehearsal": ({None}, {None}),
    "joint": ({None}, {None}),
}


def _choose(group: str, option: str | None) -> str:
    return f"{group}={option}" if option is not None else f"~{group}"


def _method_config(tmp_path: Path, method: str, generator: str | None, predictor: str | None):
    return tiny_config(tmp_path, method, _choose("generator", generator), _choose("predictor", predictor))


# -- typed groups ---------------------------------------------------------------------------------


def test_every_option_file_has_a_schema_and_every_schema_a_file():
    for group in GROUPS:
        assert set(GROUP_SCHEMAS[group]) == set(group_options(group)), group
        for option in group_options(group):
            text = (CONF_DIR / group / f"{option}.yaml").read_text()
            assert f"/schema/{group}/{option}@" in text, f"conf/{group}/{option}.yaml must name its schema first"


@pytest.mark.parametrize("group", GROUPS)
def test_every_option_of_every_group_composes_typed_and_builds(group, tmp_path):
    for option in group_options(group):
        if group == "method":
            cfg = tiny_config(tmp_path, option)
        elif group == "policy":  # the tiny widths, one per conv of this encoder
            convs = len(compose_config(["+method=finetune", f"policy={option}"]).policy.kernels)
            cfg = tiny_config(tmp_path, "finetune", f"policy={option}", f"policy.channels={[8, 16, 16, 16][:convs]}")
        else:
            cfg = tiny_config(tmp_path, "finetune", f"{group}={option}")
        node = cfg[group]
        assert OmegaConf.get_type(node) is GROUP_SCHEMAS[group][option], f"{group}={option} is not typed"
        fields = {f.name for f in dataclasses.fields(GROUP_SCHEMAS[group][option])}
        assert set(node) == fields, f"conf/{group}/{option}.yaml and its schema differ"
        _build(group, option, cfg, tmp_path)


def _build(group: str, option: str, cfg, tmp_path: Path) -> None:
    node = cfg[group]
    if group == "policy":
        from crilx.models.policy import POLICIES
        from crilx.train.augment import AugmentConfig

        params = OmegaConf.to_container(node, resolve=True)
        augment = params.pop("augment")
        params.pop("name")
        policy = POLICIES.build(node.name, frame_size=cfg.data.env.frame_size, **params)
        assert policy(torch.zeros(1, 3, 64, 64)).shape[0] == 1
        AugmentConfig(**{k: tuple(v) if isinstance(v, list) else v for k, v in augment.items()})
    elif group in ("generator", "predictor"):
        role = role_groups()[group].role_of(node.name)
        extra = {"num_actions": 7} if role is PREDICTOR else {}
        model, budget = build_part(cfg, role, num_tasks=2, device=CPU, seed=0, **extra)
        assert all(hasattr(model, m) for m in _protocol_methods(role.protocol)), f"{option} is no {role.title}"
        assert budget.steps == node.steps and budget.batch_size == node.batch_size
    elif group == "task_sequence":
        from crilx.sources import source_of

        assert isinstance(source_of(cfg).known_tasks(cfg), list)
    elif group == "logger":
        from crilx.loggers import build_logger

        logger = build_logger(cfg, tmp_path / f"log-{option}")
        logger.log({"event": "probe"})
        logger.finish()
    elif group in ("method", "replay"):
        # a replay option is built through the methods that use it (test_every_replay_option_is_some_methods)
        if group == "method":
            validate(cfg)
            strategy = build_replay(cfg, 2, CPU, seed=0)
            assert strategy.needs == REPLAYS.get(cfg.replay.name).needs


def _protocol_methods(protocol: type) -> list[str]:
    return [n for n, v in vars(protocol).items() if callable(v) and not n.startswith("_")]


def test_every_replay_option_is_some_methods():
    used = {compose_config([f"+method={m}"]).replay.name for m in group_options("method")}
    assert used == set(group_options("replay"))


def test_a_misspelt_or_added_group_key_is_refused_in_one_line(tmp_path, monkeypatch, capsys):
    cases = [
        (["+method=cril", "generator.lamda_gp=3"], "Key 'lamda_gp' not in 'WGANGPSchema'"),
        (["+method=dgr", "replay.sampel_factor=2"], "Key 'sampel_factor' not in 'DGRReplaySchema'"),
        (["+method=cril", "policy.augment.jiter=0.1"], "Key 'jiter' not in 'AugmentSchema'"),
        (["+method=cril", "predictor.code_dim=wide"], "could not be converted to Integer"),
        (["+method=dgr", "+replay.sampel_factor=2"], "replay.sampel_factor is not a setting of replay 'dgr'"),
        (["+method=cril", "+generator.lamda_gp=3"], "generator.lamda_gp is not a setting of generator 'wgangp'"),
    ]
    for argv, expected in cases:
        monkeypatch.setattr(sys, "argv", ["crilx", *argv, f"out_root={tmp_path / 'out'}"])
        with pytest.raises(SystemExit) as e:
            train_cli.main()
        err = capsys.readouterr().err.strip()
        assert e.value.code == 2 and len(err.splitlines()) == 1, err
        assert err.startswith("crilx: error: ") and expected in err, err
        assert "To append" not in err, err
    assert not list(tmp_path.rglob("results.json"))


def test_strategies_take_only_their_own_settings():
    for name in REPLAYS.names():
        params = inspect.signature(REPLAYS.get(name)).parameters.values()
        assert not [p for p in params if p.kind is inspect.Parameter.VAR_KEYWORD], f"{name} swallows unknown keys"
        settings = {p.name for p in params} - {"cfg", "num_tasks", "device", "seed"}
        assert settings == {f.name for f in dataclasses.fields(GROUP_SCHEMAS["replay"][name])} - {"name"}, name


# -- roles ----------------------------------------------------------------------------------------


def test_each_generator_name_fills_exactly_one_role():
    import crilx.models  # noqa: F401  (fills the registries)

    frame, trajectory = set(FRAME_GENERATOR.registry.names()), set(TRAJECTORY_GENERATOR.registry.names())
    assert frame == {"wgangp", "vae"} and trajectory == {"mocogan", "mocogan_whole"}
    assert not frame & trajectory
    assert set(registries()["generator"].names()) == set(group_options("generator")) == frame | trajectory
    for role in ROLES:
        for name in role.registry.names():
            assert role_groups()[role.group].role_of(name) is role
            factory = role.registry.get(name)
            missing = [m for m in _protocol_methods(role.protocol) if not hasattr(factory, m)]
            assert not missing, f"{role.title} '{name}' lacks {missing}"


def test_strategies_declare_the_roles_they_need():
    needs = {name: set(REPLAYS.get(name).needs) for name in REPLAYS.names()}
    assert needs == {
        "cril": {FRAME_GENERATOR, PREDICTOR},
        "dgr": {FRAME_GENERATOR},
        "tdgr": {TRAJECTORY_GENERATOR},
        "finetune": set(),
        "rehearsal": set(),
        "joint": set(),
    }


# -- pairings -------------------------------------------------------------------------------------


def _pairings():
    gens = [*group_options("generator"), None]
    preds = [*group_options("predictor"), None]
    return [(m, g, p) for m in group_options("method") for g in gens for p in preds]


def test_the_validator_accepts_exactly_the_pairings_that_fit(tmp_path):
    accepted = set()
    for method, gen, pred in _pairings():
        cfg = _method_config(tmp_path, method, gen, pred)
        replay = cfg.replay.name
        fits = gen in FITS[replay][0] and pred in FITS[replay][1]
        try:
            validate(cfg)
        except ConfigError as e:
            msg = str(e)
            assert not fits, f"{method} with generator={gen} predictor={pred} was refused: {msg}"
            assert len(msg.splitlines()) == 1
            assert f"method {method}: replay '{replay}'" in msg, msg
            wrong = [f"{g}={o}" for g, o in (("generator", gen), ("predictor", pred))
                     if o is not None and o not in FITS[replay][("generator", "predictor").index(g)]]
            missing = [g for g, o, ok in (("generator", gen, FITS[replay][0]), ("predictor", pred, FITS[replay][1]))
                       if o is None and None not in ok]
            assert any(w in msg for w in wrong) or any(f"as {g}, but none is chosen" in msg for g in missing), msg
            assert "allowed: " in msg
        else:
            assert fits, f"{method} with generator={gen} predictor={pred} was accepted"
            accepted.add((replay, gen, pred))
    assert accepted == {(r, g, p) for r, (gs, ps) in FITS.items() for g in gs for p in ps}


ACCEPTED = sorted({(r, g, p) for r, (gs, ps) in FITS.items() for g in gs for p in ps}, key=str)


@pytest.mark.parametrize("replay,gen,pred", ACCEPTED, ids=[f"{r}-{g}-{p}" for r, g, p in ACCEPTED])
def test_every_accepted_pairing_runs_a_smoke_sequence(replay, gen, pred, tmp_path):
    # the method of the same name as its replay strategy, with the pairing's components in place of its own
    out = run_tiny(tmp_path, replay, _choose("generator", gen), _choose("predictor", pred),
                   "train.steps=4", "train.curve_every=4", "budget.generator_steps=2", "budget.predictor_steps=2")
    assert out["status"] == "complete"


@pytest.mark.parametrize(
    "argv,names",
    [
        (["+method=tdgr", "generator=wgangp"], ["replay 'tdgr'", "generator=wgangp", "trajectory generator",
                                                "allowed: generator=mocogan"]),
        (["+method=cril", "generator=mocogan"], ["replay 'cril'", "generator=mocogan", "frame generator",
                                                 "allowed: generator=vae, generator=wgangp"]),
        (["+method=cril_vae", "~predictor"], ["replay 'cril'", "next-frame predictor", "allowed: predictor=encdec, predictor=unet"]),
        (["+method=finetune", "generator=vae"], ["replay 'finetune'", "generator=vae"]),
        (["+method=dgr", "predictor=encdec"], ["replay 'dgr'", "predictor=encdec"]),
    ],
)
def test_a_mismatch_fails_in_one_line_before_any_work(argv, names, tmp_path, monkeypatch, capsys):
    monkeypatch.setattr(sys, "argv", ["crilx", *argv, *TINY, f"out_root={tmp_path / 'out'}",
                                      f"data.root={tmp_path / 'data'}"])
    with pytest.raises(SystemExit) as e:
        train_cli.main()
    err = capsys.readouterr().err.strip()
    assert e.value.code == 2 and len(err.splitlines()) == 1, err
    assert err.startswith("crilx: error: ") and all(n in err for n in names), err
    assert not (tmp_path / "out").exists() or not any((tmp_path / "out").rglob("*.json"))
    assert not (tmp_path / "data").exists()


# -- paths ----------------------------------------------------------------------------------------


@pytest.mark.parametrize("root", ["/proc/forbidden", "/proc/forbidden/deeper", "{file}/demos"])
def test_an_unusable_data_root_fails_in_one_line(root, tmp_path, monkeypatch, capsys):
    (tmp_path / "a-file").write_text("")
    root = root.format(file=tmp_path / "a-file")
    monkeypatch.setattr(sys, "argv", ["crilx", "+method=cril", f"data.root={root}", f"out_root={tmp_path}"])
    with pytest.raises(SystemExit) as e:
        train_cli.main()
    err = capsys.readouterr().err.strip()
    assert e.value.code == 2 and len(err.splitlines()) == 1, err
    assert f"crilx: error: data.root={root} is not writable" in err, err


def test_a_data_root_yet_to_be_made_is_fine_and_not_made(tmp_path):
    cfg = tiny_config(tmp_path, "finetune", f"data.root={tmp_path / 'a' / 'b'}")
    validate(cfg)
    assert not (tmp_path / "a").exists() and not list(tmp_path.glob(".crilx-probe-*"))


def test_crilx_data_names_the_setting_of_an_unusable_path(tmp_path, capsys):
    from crilx.cli.data import main as data_main

    code = data_main(["collect", "preset=smoke", "data.root=/proc/forbidden"])
    err = capsys.readouterr().err.strip()
    assert code == 2 and len(err.splitlines()) == 1 and err.startswith("error: data.root=/proc/forbidden: "), err


def test_the_top_level_conf_is_a_working_link_to_the_package_configs():
    top = Path(__file__).resolve().parents[1] / "conf"
    assert top.is_symlink() and top.resolve() == CONF_DIR.resolve()
    assert (top / "config.yaml").is_file()
