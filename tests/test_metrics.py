import json
import math

import numpy as np
import pytest

from crilx.metrics import (
    as_matrix,
    bwt,
    final_average,
    forgetting,
    omega_all,
    omega_base,
    omega_new,
    summarize,
)

R3 = [[0.9, None, None], [0.6, 0.8, None], [0.3, 0.5, 0.7]]


def approx(x):
    return pytest.approx(x, abs=1e-9)


def test_three_tasks_scalar_ideal():
    assert omega_base(R3, 1.0) == approx(0.45)  # (0.6 + 0.3) / 2
    assert omega_new(R3) == approx(0.75)  # (0.8 + 0.7) / 2
    assert omega_all(R3, 1.0) == approx(0.6)  # ((0.6+0.8)/2 + (0.3+0.5+0.7)/3) / 2
    assert final_average(R3) == approx(0.5)
    assert bwt(R3) == approx(-0.45)  # ((0.3-0.9) + (0.5-0.8)) / 2
    assert forgetting(R3) == [approx(0.6), approx(0.3)]


def test_scalar_ideal_scales_the_normalised_omegas_only():
    assert omega_base(R3, 0.5) == approx(0.9)
    assert omega_all(R3, 0.5) == approx(1.2)
    assert summarize(R3, 0.5)["omega_new"] == approx(0.75)


def test_per_task_ideal_divides_each_task_by_its_own_ceiling():
    ideal = [0.9, 0.8, 1.0]
    assert omega_base(R3, ideal) == approx((0.6 / 0.9 + 0.3 / 0.9) / 2)
    row2 = (0.6 / 0.9 + 0.8 / 0.8) / 2
    row3 = (0.3 / 0.9 + 0.5 / 0.8 + 0.7 / 1.0) / 3
    assert omega_all(R3, ideal) == approx((row2 + row3) / 2)


def test_two_tasks():
    R = [[1.0, None], [0.4, 0.9]]
    s = summarize(R, 0.8)
    assert s["omega_base"] == approx(0.5)
    assert s["omega_new"] == approx(0.9)
    assert s["omega_all"] == approx(0.8125)
    assert s["final_average"] == approx(0.65)
    assert s["bwt"] == approx(-0.6)
    assert s["forgetting"] == [approx(0.6)]
    assert s["forgetting_mean"] == approx(0.6)
    assert s["tasks_learned"] == 2


def test_single_task_leaves_the_sums_undefined():
    s = summarize([[0.7]], 1.0)
    assert s["omega_base"] is None
    assert s["omega_new"] is None
    assert s["omega_all"] is None
    assert s["bwt"] is None
    assert s["forgetting"] == []
    assert s["forgetting_mean"] is None
    assert s["final_average"] == approx(0.7)


def test_a_task_with_zero_accuracy_is_a_number_not_undefined():
    R = [[0.0, None], [0.0, 0.5]]
    s = summarize(R, 1.0)
    assert s["omega_base"] == 0.0
    assert s["bwt"] == 0.0
    assert s["forgetting"] == [0.0]
    assert s["final_average"] == approx(0.25)


def test_zero_ideal_gives_none_without_crashing():
    assert omega_base(R3, 0.0) is None
    assert omega_all(R3, 0.0) is None
    assert omega_base(R3, None) is None
    s = summarize(R3, 0)
    assert s["omega_new"] == approx(0.75)
    assert s["omega_base"] is None


def test_a_zero_ideal_for_one_task_only_spoils_the_metrics_that_use_it():
    ideal = [0.9, 0.0, 1.0]
    assert omega_base(R3, ideal) == approx(0.5)
    assert omega_all(R3, ideal) is None


def test_too_short_ideal_vector_is_an_error():
    with pytest.raises(ValueError, match="alpha_ideal"):
        omega_all(R3, [1.0, 1.0])


def test_partial_run_is_measured_over_the_tasks_it_learned():
    partial = [[0.9, None, None], [0.5, 0.8, None]]
    with_empty_row = partial + [[None, None, None]]
    for R in (partial, with_empty_row):
        s = summarize(R, 1.0)
        assert s["tasks_learned"] == 2
        assert s["omega_base"] == approx(0.5)
        assert s["omega_new"] == approx(0.8)
        assert s["bwt"] == approx(-0.4)
        assert s["final_average"] == approx(0.65)


def test_missing_entries_are_left_out_of_their_sums():
    R = [[0.9], [None, 0.8], [0.3, None, 0.7]]
    assert omega_base(R, 1.0) == approx(0.3)
    assert omega_all(R, 1.0) == approx((0.8 + 0.5) / 2)
    assert bwt(R) == approx(-0.6)
    assert forgetting(R) == [approx(0.6), None]
    assert summarize(R, 1.0)["forgetting_mean"] == approx(0.6)


def test_array_with_nan_matches_lists_with_none():
    arr = np.array([[0.9, np.nan, np.nan], [0.6, 0.8, np.nan], [0.3, 0.5, 0.7]])
    assert summarize(arr, [0.9, 0.8, 1.0]) == summarize(R3, [0.9, 0.8, 1.0])


def test_offline_single_row_averages_every_task():
    assert final_average([[1.0, 0.8, 0.9]]) == approx(0.9)
    assert summarize([[1.0, 0.8, 0.9]], 1.0)["omega_all"] is None


def test_empty_matrix_is_undefined_everywhere():
    s = summarize([], 1.0)
    assert s["final_average"] is None
    assert s["tasks_learned"] == 0


def test_summary_never_contains_nan():
    R = [[math.nan], [None, math.nan], [math.inf, None, 0.7]]
    json.dumps(summarize(R, [0.0, None, 1.0]), allow_nan=False)


def test_as_matrix_pads_ragged_rows():
    arr = as_matrix([[0.5], [0.1, 0.2]])
    assert arr.shape == (2, 2)
    assert math.isnan(arr[0, 1])
