import sys

import pytest
import sweepcells

from baselines.sweep import CellFailure, format_failures, run_cells

CELLS = [{"seed": s} for s in range(6)]


@pytest.mark.parametrize("workers", [1, 2])
def test_results_in_cell_order_and_equal_to_a_serial_run(workers):
    serial = [sweepcells.seeded_draw(c) for c in CELLS]
    got = run_cells(sweepcells.seeded_draw, CELLS, workers=workers, progress=False)
    assert [g["seed"] for g in got] == [c["seed"] for c in CELLS]
    assert [g["x"] for g in got] == [s["x"] for s in serial]
    pids = {g["pid"] for g in got}
    if workers == 1:
        assert pids == {serial[0]["pid"]}  # serial: in this process
    else:
        assert serial[0]["pid"] not in pids and len(pids) <= 2  # a pool of at most 2 other processes


@pytest.mark.parametrize("workers", [1, 2])
def test_a_failing_cell_is_reported_and_the_others_finish(workers):
    got = run_cells(sweepcells.fails_on_three, CELLS, workers=workers, progress=False)
    assert [g for i, g in enumerate(got) if i != 3] == [0, 1, 4, 16, 25]
    bad = got[3]
    assert isinstance(bad, CellFailure)
    assert (bad.index, bad.cell, bad.error_type) == (3, {"seed": 3}, "ZeroDivisionError")
    assert "seed 3 divides by zero" in bad.message and "fails_on_three" in bad.traceback
    report = format_failures(got)
    assert report.startswith("1 of 6 cells failed") and "{'seed': 3}" in report and "ZeroDivisionError" in report


def test_empty_grid_and_more_workers_than_cells():
    assert run_cells(sweepcells.seeded_draw, [], workers=2, progress=False) == []
    one = run_cells(sweepcells.seeded_draw, CELLS[:1], workers=8, progress=False)
    assert one[0]["x"] == sweepcells.seeded_draw(CELLS[0])["x"]


@pytest.mark.parametrize("kwargs, match", [
    ({"workers": 0}, "workers"), ({"workers": 1.5}, "workers"), ({"workers": "2"}, "workers"),
    ({"workers": True}, "workers"), ({"backend": "dask"}, "backend"), ({"ray_address": "auto"}, "ray_address"),
    ({"backend": "ray", "ray_address": " "}, "ray_address"),
])
def test_bad_arguments_name_the_parameter(kwargs, match):
    with pytest.raises(ValueError, match=match):
        run_cells(sweepcells.seeded_draw, CELLS, progress=False, **kwargs)


def test_ray_backend_without_ray_tells_how_to_install(monkeypatch):
    monkeypatch.setitem(sys.modules, "ray", None)  # as if Ray were not installed
    with pytest.raises(ImportError, match=r"pip install 'hydrofoil-env\[ray\]'"):
        run_cells(sweepcells.seeded_draw, CELLS, backend="ray", progress=False)


def test_cli_helpers_parse_validate_and_map():
    import argparse

    from baselines.sweep import add_sweep_args, run_cells_from_args, sweep_map

    p = add_sweep_args(argparse.ArgumentParser())
    args = p.parse_args(["--workers", "2"])
    assert (args.workers, args.backend, args.ray_address) == (2, "local", None)
    assert p.parse_args([]).workers is None  # default: all CPUs
    got = run_cells_from_args(args, sweepcells.fails_on_three, CELLS, progress=False)
    mapped = sweep_map(args, progress=False)(sweepcells.fails_on_three, iter(CELLS))
    assert [g for g in got if not isinstance(g, CellFailure)] == [0, 1, 4, 16, 25]
    assert [type(g) for g in mapped] == [type(g) for g in got] and mapped[:3] == got[:3] and mapped[4:] == got[4:]
    for bad in (["--workers", "0"], ["--workers", "-1"], ["--workers", "2.0"], ["--workers", "x"]):
        with pytest.raises(SystemExit):
            p.parse_args(bad)
    with pytest.raises(ValueError, match="--ray-address needs --backend ray"):
        sweep_map(p.parse_args(["--ray-address", "auto"]))
