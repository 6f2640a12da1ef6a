import json
from pathlib import Path

import numpy as np
import pytest
from matplotlib.image import imread

from crilx.cli.report import main
from crilx.report import NoResultsError, build_report
from crilx.report.build import assemble
from crilx.report.collect import ResultsError, collect, find_replay, load_run, order_methods
from report_fixtures import ACCURACY, build_sweep, joint_results, results, write_replay, write_run

EXPECTED_FILES = {
    "table1.md",
    "table1.tex",
    "success.md",
    "success.tex",
    "accuracy.md",
    "accuracy.tex",
    "forgetting_curve.png",
    "forgetting_curve.pdf",
    "success_bars.png",
    "success_bars.pdf",
    "replay.png",
    "summary.json",
    "README.md",
    "headline.md",
    "budget.md",
    "end_reasons.md",
    "success_by_task.png",
    "success_by_task.pdf",
    "accuracy_by_task.png",
    "accuracy_by_task.pdf",
    "success_matrix.png",
}


@pytest.fixture(scope="module")
def report(tmp_path_factory):
    sweep = build_sweep(tmp_path_factory.mktemp("sweep"))
    out = sweep / "out"
    summary = build_report(sweep, out)
    return sweep, out, summary


def table_rows(markdown: str, section: str) -> dict[str, list[str]]:
    """Rows of the Markdown table under a bold section title, keyed by method."""
    lines = markdown.split(f"**{section}")[1].split("\n\n")[1].splitlines()
    return {cells[0]: cells[1:] for cells in ([c.strip() for c in line.strip("|").split("|")] for line in lines[2:])}


def test_every_file_is_written(report):
    _, out, summary = report
    assert {p.name for p in out.iterdir()} == EXPECTED_FILES
    assert {p.name for p in summary.files} == EXPECTED_FILES
    for name in EXPECTED_FILES:
        assert (out / name).stat().st_size > 0


def test_table1_rows_and_hand_computed_numbers(report):
    _, out, _ = report
    rows = table_rows((out / "table1.md").read_text(), "Action-prediction accuracy")
    assert list(rows) == ["finetune", "cril", "rehearsal", "joint"]
    # finetune, alpha_ideal = joint's row (1.0, 1.0, 0.8):
    # seed 1: base (0.3+0.1)/2 = 0.2, new (0.8+0.9)/2 = 0.85, all ((0.3+0.8)/2 + (0.1+0.2+0.9/0.8)/3)/2 = 0.5125
    # seed 2: base (0.2+0.0)/2 = 0.1, new (0.9+0.7)/2 = 0.8,  all ((0.2+0.9)/2 + (0.0+0.3+0.7/0.8)/3)/2 = 0.4708
    assert rows["finetune"] == [
        "2",
        "0.150 ± 0.071",
        "0.825 ± 0.035",
        "0.492 ± 0.029",
        "0.367 ± 0.047",
        "-0.700 ± 0.000",
        "0.700 ± 0.000",
    ]
    # the offline run has a final average only: (1.0 + 1.0 + 0.8) / 3
    assert rows["joint"] == ["1", "—", "—", "—", "0.933", "—", "—"]
    # the partial third cril seed is left out: two seeds
    assert rows["cril"][0] == "2"


def test_success_table_has_the_expert_ceiling(report):
    _, out, _ = report
    rows = table_rows((out / "success.md").read_text(), "Final success")
    assert list(rows) == ["finetune", "cril", "rehearsal", "joint", "expert"]
    # finetune's last success rows: (0.05, 0.1, 0.45) and (0.0, 0.15, 0.35)
    assert rows["finetune"] == ["2", "0.025 ± 0.035", "0.125 ± 0.035", "0.400 ± 0.071", "0.183 ± 0.024"]
    assert rows["expert"][1:] == ["1.000 ± 0.000", "0.900 ± 0.000", "0.950 ± 0.000", "0.950 ± 0.000"]
    accuracy = table_rows((out / "accuracy.md").read_text(), "Final accuracy")
    assert accuracy["joint"] == ["1", "1.000", "1.000", "0.800", "0.933"]


def test_latex_uses_booktabs(report):
    _, out, _ = report
    for name in ("table1.tex", "success.tex", "accuracy.tex"):
        tex = (out / name).read_text()
        assert r"\toprule" in tex and r"\midrule" in tex and r"\bottomrule" in tex
    tex = (out / "table1.tex").read_text()
    assert r"$\Omega_{\mathrm{base}}$" in tex
    assert r"finetune & 2 & $0.150 \pm 0.071$" in tex
    assert r"\emph{Closed-loop success rate}" in tex


def test_readme_states_ideal_source_and_missing(report):
    _, out, _ = report
    readme = (out / "README.md").read_text()
    assert "α_ideal (accuracy): per task, the offline run(s) joint seed 1 (mean over 1 seed)" in readme
    missing = next(line for line in readme.splitlines() if line.startswith("Missing:"))
    assert "cril seed=3 is partial (2 of 3 tasks)" in missing
    assert "joint has 1 seed, others up to 2 (missing seed 2)" in missing
    for link in ("table1.md", "success.tex", "forgetting_curve.png", "success_bars.pdf", "replay.png"):
        assert f"({link})" in readme


def test_summary_json_holds_the_numbers(report):
    _, out, summary = report
    data = json.loads((out / "summary.json").read_text(), parse_constant=pytest.fail)
    finetune = data["methods"]["finetune"]["accuracy"]
    assert finetune["omega_base"]["mean"] == pytest.approx(0.15)
    assert finetune["omega_base"]["n"] == 2
    assert data["alpha_ideal"]["accuracy"]["value"] == [1.0, 1.0, 0.8]
    partial = [r for r in data["runs"] if r["method"] == "cril" and r["seed"] == 3]
    assert partial[0]["used"] is False and partial[0]["accuracy"]["tasks_learned"] == 2
    assert data["replay"][0]["image"].endswith("replay/task3/trajectories.png")
    assert summary.missing == tuple(data["missing"])


def test_runs_are_grouped_by_their_keys_not_their_folders(report):
    sweep, _, _ = report
    finetune = [r for r in collect(sweep).runs if r.method == "finetune"]
    assert sorted(r.seed for r in finetune) == [1, 2]
    assert any("misc" in r.path.parts for r in finetune)


def test_figures_are_real_images(report):
    _, out, _ = report
    curve = imread(out / "forgetting_curve.png")
    assert curve.shape[0] > 300 and curve.shape[1] > 600
    assert (out / "forgetting_curve.pdf").read_bytes().startswith(b"%PDF")
    replay = imread(out / "replay.png")
    assert replay.shape[1] > 600


def test_report_is_reproducible(report, tmp_path):
    sweep, out, _ = report
    build_report(sweep, tmp_path / "again")
    for name in ("table1.md", "summary.json", "forgetting_curve.pdf"):
        if name == "summary.json":
            a = json.loads((out / name).read_text())
            b = json.loads((tmp_path / "again" / name).read_text())
            assert a["methods"] == b["methods"]
        else:
            assert (out / name).read_bytes() == (tmp_path / "again" / name).read_bytes()


def test_without_offline_run_rehearsal_stands_in_and_says_so(tmp_path):
    data = assemble(build_sweep(tmp_path, joint=False))
    ideal = data.ideals["accuracy"]
    assert "rehearsal's last row stands in" in ideal.line
    assert ideal.value == pytest.approx((0.9, 0.9, 0.95))  # mean of rehearsal's last rows
    # finetune seed 1 Omega_base = (0.3/0.9 + 0.1/0.9) / 2
    base = data.per_run[next(r.path for r in data.runs if r.label == "finetune seed=1")]["accuracy"]["omega_base"]
    assert base == pytest.approx(0.4 / 1.8)


def test_ideal_fallback_is_an_option(tmp_path):
    data = assemble(build_sweep(tmp_path, joint=False), ideal_fallback="cril")
    assert "cril's last row stands in" in data.ideals["accuracy"].line


def test_without_offline_or_fallback_omegas_are_unnormalised(tmp_path):
    write_run(tmp_path, results("finetune", 1, ACCURACY[("finetune", 1)]))
    data = assemble(tmp_path)
    assert data.ideals["accuracy"].value == 1.0
    assert "α_ideal = 1" in data.ideals["accuracy"].line
    assert data.table1["accuracy"].rows[0].cells[0].mean == pytest.approx(0.2)


def test_fewer_seeds_and_partial_only_methods_are_reported(tmp_path):
    for (method, seed), rows in ACCURACY.items():
        if (method, seed) != ("finetune", 2):
            write_run(tmp_path, results(method, seed, rows))
    write_run(tmp_path, results("tdgr", 1, [[0.9], [0.5, 0.8]]))
    data = assemble(tmp_path)
    assert list(data.selections) == ["finetune", "tdgr", "cril", "rehearsal"]
    assert any(line.startswith("finetune has 1 seed, others up to 2 (missing seed 2)") for line in data.missing)
    assert any("tdgr seed=1 is partial (2 of 3 tasks)" in line for line in data.missing)
    tdgr = next(r for r in data.table1["accuracy"].rows if r.name == "tdgr")
    assert tdgr.mark == "†"
    assert tdgr.cells[3].mean == pytest.approx(0.65)  # final average over the two tasks it learned
    build_report(tmp_path, tmp_path / "out")
    headline = (tmp_path / "out" / "headline.md").read_text()
    assert "| tdgr† | 1 |" in headline and "tdgr after task 2 of 3" in headline
    assert "| cril | 2 |" in headline  # complete runs carry no mark


def test_without_success_there_is_no_success_table(tmp_path):
    data = assemble(build_sweep(tmp_path, success=False, partial=False))
    assert data.final["success"] is None
    assert "success" not in data.table1
    assert any("no run has success rates" in line for line in data.missing)


def test_duplicate_method_and_seed_keeps_the_complete_run(tmp_path):
    write_run(tmp_path, results("cril", 1, ACCURACY[("cril", 1)]), "a")
    write_run(tmp_path, results("cril", 1, [[0.9]]), "b")
    found = collect(tmp_path)
    assert len(found.runs) == 1 and found.runs[0].complete
    assert found.duplicates[0][0].parent.name == "b"


def test_unparseable_results_are_named_and_skipped(tmp_path, capsys):
    write_run(tmp_path, results("cril", 1, ACCURACY[("cril", 1)], curve=[], success=None))
    bad = tmp_path / "broken" / "results.json"
    bad.parent.mkdir()
    bad.write_text("{not json")
    assert main([str(tmp_path), "--out", str(tmp_path / "rep")]) == 0
    err = capsys.readouterr().err
    assert "warning: skipped broken/results.json: does not parse" in err
    assert "broken/results.json" in (tmp_path / "rep" / "README.md").read_text()


def test_empty_directory_fails_with_one_clear_line(tmp_path, capsys):
    assert main([str(tmp_path)]) == 1
    err = capsys.readouterr().err.strip().splitlines()
    assert err == [f"crilx-report: error: no usable results.json under {tmp_path}"]
    assert not (tmp_path / "report").exists()


def test_missing_directory_fails_cleanly(tmp_path, capsys):
    assert main([str(tmp_path / "nope")]) == 1
    assert "is not a directory" in capsys.readouterr().err


def test_build_report_raises_on_no_results(tmp_path):
    with pytest.raises(NoResultsError):
        build_report(tmp_path, tmp_path / "out")


def test_default_out_is_inside_the_directory(tmp_path, capsys):
    write_run(tmp_path, results("cril", 1, ACCURACY[("cril", 1)], curve=[], success=None))
    assert main([str(tmp_path)]) == 0
    assert (tmp_path / "report" / "table1.md").is_file()
    assert "wrote" in capsys.readouterr().out


def test_load_run_rejects_malformed_files(tmp_path):
    path = write_run(tmp_path, {"method": "cril", "tasks": ["a"], "accuracy": [[1.0]]}, "x") / "results.json"
    with pytest.raises(ResultsError, match="seed"):
        load_run(path)
    path.write_text(json.dumps({**results("cril", 1, [[0.9]]), "accuracy": [["high"]]}))
    with pytest.raises(ResultsError, match="number"):
        load_run(path)


def test_status_complete_with_missing_rows_counts_as_partial(tmp_path):
    run_dir = write_run(tmp_path, results("cril", 1, [[0.9]], status="complete"))
    assert not load_run(run_dir / "results.json").complete


def test_replay_prefers_the_last_task_and_whole_trajectories(tmp_path):
    run_dir = write_run(tmp_path, results("cril", 1, ACCURACY[("cril", 1)]))
    write_replay(run_dir, 2)
    write_replay(run_dir, 3, ("first_frames",))
    found = find_replay(load_run(run_dir / "results.json"))
    assert (found.task, found.kind) == (3, "first_frames")
    write_replay(run_dir, 3, ("trajectories",))
    assert find_replay(load_run(run_dir / "results.json")).kind == "trajectories"


def test_method_order_follows_the_paper_then_alphabet():
    assert order_methods(["zeta", "joint", "cril", "alpha", "finetune", "dgr"]) == [
        "finetune",
        "dgr",
        "cril",
        "joint",
        "alpha",
        "zeta",
    ]


def test_replay_figure_stacks_one_panel_per_method(tmp_path):
    sweep = build_sweep(tmp_path, partial=False)
    dgr = write_run(sweep, results("dgr", 1, ACCURACY[("cril", 1)]))
    write_replay(dgr, 3, ("first_frames",))
    titles = [title for title, _ in assemble(sweep).panels]
    assert titles[0].startswith("dgr (seed 1): separately generated images replayed before task 3 (drawer-open-v3)")
    assert titles[1].startswith("cril (seed 1): generated trajectories")


def test_results_path_is_not_a_directory(tmp_path):
    path = Path(tmp_path / "file.txt")
    path.write_text("x")
    with pytest.raises(NoResultsError):
        assemble(path)


def test_headline_leads_with_success_and_accuracy_against_rehearsal(report):
    _, out, _ = report
    text = (out / "headline.md").read_text()
    rows = {line.split("|")[1].strip(): [c.strip() for c in line.split("|")[2:-1]]
            for line in text.splitlines() if line.startswith("| ") and not line.startswith("| method")}
    # cril's final success rows: seed 1 (0.7+0.8+0.9)/2/3 = 0.4, seed 2 (0.7+0.7+0.8)/2/3 = 0.3667: mean 0.3833,
    # t interval 0.3833 +- 12.706 x 0.02357 / sqrt(2) = [0.17, 0.60]
    assert rows["cril"][1] == "0.383 [0.17, 0.60]"
    assert rows["rehearsal"][2].startswith("1.00 [")
    assert rows["joint"][0] == "1" and list(rows)[-1] == "joint"  # the offline model comes last
    # joint has seed 1 only, so its ratio reads rehearsal's seed 1 alone, not the mean of both rehearsal seeds:
    # joint 0.4667 / rehearsal seed 1 (0.45 x 3) / 3 = 1.04 (and not 0.4667 / 0.4583 = 1.02); no interval over 1 seed
    assert rows["joint"][2] == "1.04 (1 shared seed)"
    assert "95% t interval" in text and "resampling seeds" in text


def test_success_table_prints_wilson_intervals(report):
    _, out, _ = report
    text = (out / "success.md").read_text()
    assert "Wilson 95% intervals" in text
    # finetune task 1: seed 1 0.1/2 -> 0 of 10 ... seed 2 0.0 -> 0 of 10: 0 of 20, Wilson [0.00, 0.16]
    line = next(ln for ln in text.split("Wilson 95% intervals")[1].splitlines() if ln.startswith("| finetune"))
    assert "0.000 [0.00, 0.16]" in line


def test_end_reasons_and_budget_tables(report):
    _, out, _ = report
    ends = (out / "end_reasons.md").read_text()
    assert "success / a stop before success / the step cap" in ends
    line = next(ln for ln in ends.splitlines() if ln.startswith("| rehearsal"))
    assert "0.40 / 0.30 / 0.30 (" in line  # task 1: 4 + 4 successes of 20, then 3 + 3 stops
    budget = (out / "budget.md").read_text()
    line = next(ln for ln in budget.splitlines() if ln.startswith("| joint"))
    assert "1,200" in line  # the offline model's policy updates, as every sequential method's
    line = next(ln for ln in budget.splitlines() if ln.startswith("| rehearsal"))
    assert line.endswith("| Fixture CPU (1); not recorded (1) |")  # which CPU each wall time was measured on


def test_an_ideal_near_zero_prints_a_dash_and_says_why(tmp_path):
    sweep = build_sweep(tmp_path / "s")
    joint = joint_results()
    joint["success"] = [[0.033, 0.5, 0.4]]
    write_run(sweep, joint)
    out = tmp_path / "out"
    build_report(sweep, out)
    text = (out / "table1.md").read_text()
    assert "α_ideal below 0.3 for reach-v3 (0.03)" in text
    rows = table_rows(text, "Closed-loop success rate")
    assert rows["rehearsal"][1] == "—" and rows["rehearsal"][3] == "—"  # Ω_base and Ω_all
    assert rows["rehearsal"][2] != "—"  # Ω_new needs no ideal


def test_replay_fidelity_table_from_replay_stats(tmp_path):
    sweep = build_sweep(tmp_path / "s", partial=False)
    fid = {"kid": 0.5, "identifiability": 0.25, "variety": 0.125, "action_tv": 0.75, "stop_rate": 0.0,
           "length_mean": 40.0, "real_length_mean": 37.0, "episodes": 20, "frames": 800}
    for seed in (1, 2):
        data = results("cril", seed, ACCURACY[("cril", seed)],
                       replay_stats=[{"stage": 0}, {"stage": 1, "fidelity": {"0": fid}}])
        write_run(sweep, data)
    out = tmp_path / "out"
    build_report(sweep, out)
    line = next(ln for ln in (out / "fidelity.md").read_text().splitlines() if ln.startswith("| cril"))
    assert line.split("|")[2:11] == [" 2 ", " reach-v3 ", " 0.500 ", " 0.250 ", " 0.125 ", " 0.750 ", " 0.000 ",
                                     " 40.000 ", " 37.000 "]


def test_fidelity_table_keeps_small_kids_readable(tmp_path):
    """KIDs of ~1e-4 print with their digits, not as 0.000, so two replays can still be ranked."""
    sweep = build_sweep(tmp_path / "s", partial=False)
    fid = {"kid": 8.86e-05, "identifiability": 1.0, "action_tv": 0.5, "stop_rate": 0.0, "length_mean": 1.0,
           "real_length_mean": 57.0, "episodes": 20, "frames": 20}
    write_run(sweep, results("dgr", 1, ACCURACY[("cril", 1)], replay_stats=[{"stage": 0}, {"stage": 1, "fidelity": {"0": fid}}]))
    out = tmp_path / "out"
    build_report(sweep, out)
    line = next(ln for ln in (out / "fidelity.md").read_text().splitlines() if ln.startswith("| dgr"))
    assert line.split("|")[4] == " 8.86e-05 "


def test_record_copies_complete_runs_and_seed_zero_replay_only(tmp_path):
    from crilx.report.record import record

    src = tmp_path / "sweep"
    for seed in (0, 1):
        run_dir = write_run(src, results("cril", seed, ACCURACY[("cril", 1)]))
        write_replay(run_dir, 3)
    write_run(src, results("cril", 3, [[0.9]]))  # partial: not recorded
    written = record(src, tmp_path / "rec")
    assert sorted(p.parent.name for p in written) == ["seed=0", "seed=1"]
    assert (tmp_path / "rec" / "cril" / "seed=0" / "replay" / "task3" / "trajectories.png").is_file()
    assert not (tmp_path / "rec" / "cril" / "seed=1" / "replay").exists()
    assert record(src, tmp_path / "rec") == []  # unchanged runs are left alone


def test_memory_table_shows_what_each_method_keeps_after_each_task(tmp_path):
    sweep = build_sweep(tmp_path / "s", partial=False)
    for seed in (1, 2):
        data = results("rehearsal", seed, ACCURACY[("rehearsal", seed)])
        data["spent"]["stages"] = [{"memory_bytes": b} for b in (1_000_000, 2_000_000, 3_000_000)]
        write_run(sweep, data)
    out = tmp_path / "out"
    build_report(sweep, out)
    line = next(ln for ln in (out / "memory.md").read_text().splitlines() if ln.startswith("| rehearsal"))
    assert line.split("|")[3:6] == [" 1.0 ", " 2.0 ", " 3.0 "]
    from crilx.report.build import _memory_series, _used_runs, assemble

    series = dict(_memory_series(_used_runs(assemble(sweep))))
    assert series["rehearsal"] == [1.0, 2.0, 3.0] and (out / "memory.png").stat().st_size > 0


def test_stage_curves_and_mean_matrices_by_hand(report):
    from crilx.report.build import _mean_matrices, _stage_bands

    sweep, _, _ = report
    data = assemble(sweep)
    bands, refs = _stage_bands(data.selections, "success")
    cril = next(b for b in bands if b.method == "cril")
    # success is accuracy / 2; after task 2: seed 1 (0.4+0.45)/2, seed 2 (0.35+0.4)/2
    assert list(cril.steps) == [1, 2, 3]
    assert cril.mean[1] == pytest.approx((0.425 + 0.375) / 2)
    assert [r.label for r in refs] == ["joint (offline, final)"]
    panels = dict(_mean_matrices(data.selections, "success"))
    matrix = panels["cril (n=2)"]
    assert matrix[2, 0] == pytest.approx(0.35) and matrix[1, 1] == pytest.approx(0.425)
    assert np.isnan(matrix[0, 1])


def test_paper_table_only_for_the_papers_ten_tasks(tmp_path, report):
    from crilx.report.paper import PAPER_FINAL_ACCURACY, PAPER_TASKS

    _, out, _ = report
    assert not (out / "paper.md").exists()
    n = len(PAPER_TASKS)
    for method, seed, level in (("cril", 0, 0.8), ("cril", 1, 0.9), ("finetune", 0, 0.3)):
        acc = [[level] * (i + 1) + [None] * (n - i - 1) for i in range(n)]
        data = results(method, seed, [[level]], tasks=list(PAPER_TASKS), accuracy=acc,
                       success=[[None if v is None else v / 2 for v in r] for r in acc], rollouts=[],
                       curve=[], task_boundaries=[t * 100 for t in range(n)], status="complete",
                       expert_success=[1.0] * n)
        write_run(tmp_path / "ten", data)
    build_report(tmp_path / "ten", tmp_path / "out")
    rows = {ln.split("|")[1].strip(): [c.strip() for c in ln.split("|")[2:-1]]
            for ln in (tmp_path / "out" / "paper.md").read_text().splitlines() if ln.startswith("| ") and "---" not in ln}
    assert rows["cril"][0] == f"{PAPER_FINAL_ACCURACY['cril']:.2f}"
    assert rows["cril"][1].startswith("0.850 ± 0.07")
    assert rows["cril"][2] == f"{0.85 - PAPER_FINAL_ACCURACY['cril']:+.2f}"
    assert rows["cril"][3].startswith("0.425")
    assert rows["finetune"][2] == f"{0.3 - PAPER_FINAL_ACCURACY['finetune']:+.2f}"


def test_a_generated_block_replaces_only_its_contents_and_a_missing_one_is_named(tmp_path):
    from crilx.report.blocks import replace_block, update_file

    text = "a\n<!-- results:x -->\nold\n<!-- /results:x -->\nb\n<!-- results:y -->\nkeep\n<!-- /results:y -->\n"
    assert replace_block(text, "x", "new\n") == text.replace("old", "new")
    with pytest.raises(ValueError, match="no block <!-- results:z -->"):
        replace_block(text, "z", "new")
    path = tmp_path / "README.md"
    path.write_text("no markers\n")
    with pytest.raises(ValueError, match="README.md has no block"):
        update_file(path, "x", "new")
    assert path.read_text() == "no markers\n"  # nothing half-written


def test_the_machine_is_read_from_cpuinfo_and_falls_back_without_it(tmp_path):
    from crilx.machine import describe

    info = tmp_path / "cpuinfo"
    info.write_text("processor\t: 0\nmodel name\t: Test EPYC 7B13\nflags\t\t: fpu sse2 avx2 fma\n\n"
                    "processor\t: 1\nmodel name\t: Test EPYC 7B13\nflags\t\t: fpu sse2 avx2 fma\n")
    m = describe(info)
    assert m["cpu"] == "Test EPYC 7B13" and m["isa"] == ["avx2"] and m["cores"] >= 1
    m = describe(tmp_path / "missing")
    assert m["cpu"] and m["isa"] == []  # platform's name of the machine, no extensions claimed
