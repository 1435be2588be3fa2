"""hydrofoil-benchmark on a tiny grid: JSON schema, aggregation from the runs, seeds, cells, cache, errors."""

import json
import os
import pickle

import numpy as np
import pytest

pytest.importorskip("stable_baselines3")

from agents import benchmark, seeds  # noqa: E402
from agents.train import main as train_main  # noqa: E402

ROW_KEYS = {"controller", "sea_state", "heading_deg", "rms_accel_steering_mps2_mean", "rms_accel_steering_mps2_std",
            "rms_accel_steering_mps2_ci95", "broaches", "hull_contacts", "crashed_runs", "crash_rate",
            "crash_rate_ci95", "n_survivors", "termination_causes", "n_seeds", "seeds", "improvement_over_acs_pct"}


@pytest.fixture(scope="module")
def model_path(tmp_path_factory):
    out = tmp_path_factory.mktemp("bench") / "run"
    assert train_main(["--timesteps", "128", "--n-envs", "2", "--seed", "5", "--out", str(out),
                       "--set", "n_steps=64", "--set", "batch_size=64", "--set", "n_epochs=1",
                       "--set", "max_episode_steps=50", "--eval-freq", "0", "--no-progress-bar"]) == 0
    return str(out / "final_model.zip")


@pytest.fixture(scope="module")
def bench(model_path, tmp_path_factory):
    d = tmp_path_factory.mktemp("out")
    argv = ["--model", model_path, "--sea-states", "3", "--headings", "0", "180", "--seeds", "2",
            "--duration-s", "20", "--warmup-s", "5", "--json", str(d / "b.json"), "--markdown", str(d / "b.md"),
            "--plot", str(d / "b.png"), "--no-progress"]
    assert benchmark.main(argv) == 0
    return d, json.loads((d / "b.json").read_text())


def test_json_schema_and_rows_from_runs(bench):
    d, out = bench
    rows, runs = out["rows"], out["runs"]
    assert len(runs) == 3 * 2 * 2 and len(rows) == 3 * 2
    assert {(r["controller"], r["heading_deg"]) for r in rows} == {(c, h) for c in ("model", "acs", "none")
                                                                   for h in (0.0, 180.0)}
    for r in rows:
        assert ROW_KEYS <= set(r), ROW_KEYS - set(r)
        mine = [x for x in runs if (x["controller"], x["heading_deg"]) == (r["controller"], r["heading_deg"])]
        alive = [x for x in mine if not x["terminated"]]
        assert r["crashed_runs"] == len(mine) - len(alive) and r["n_survivors"] == len(alive)
        v = np.array([x["rms_accel_steering_mps2"] for x in alive])
        if len(alive) == 2:
            assert r["rms_accel_steering_mps2_mean"] == pytest.approx(v.mean())
            assert r["rms_accel_steering_mps2_std"] == pytest.approx(v.std(ddof=1))
        assert r["broaches"] == sum(x["broaches"] for x in mine)
        assert {"terminated_at_s", "termination_cause", "foilborne_s"} <= set(mine[0])
        assert r["seeds"] == seeds.benchmark_seeds(2) and r["n_seeds"] == 2
    by = {(r["controller"], r["heading_deg"]): r for r in rows}
    for h in (0.0, 180.0):
        a, m = by[("acs", h)], by[("model", h)]
        assert a["improvement_over_acs_pct"] is None
        if a["crashed_runs"] or m["crashed_runs"]:
            assert m["improvement_over_acs_pct"] is None and m["improvement_note"] == benchmark.NA_CRASHES
        else:
            assert m["improvement_over_acs_pct"] == pytest.approx(
                100 * (1 - m["rms_accel_steering_mps2_mean"] / a["rms_accel_steering_mps2_mean"]))
    # trim held in sea state 3 head seas does worse than the ACS: it crashes (both seeds, measured at the env's
    # 100 components / "call" sampling) or, flying, is rougher (1.7x at 200 / "step"): the benchmark resolves them
    none, acs = by[("none", 0.0)], by[("acs", 0.0)]
    assert none["crashed_runs"] > acs["crashed_runs"] or (
        none["rms_accel_steering_mps2_mean"] > 1.3 * acs["rms_accel_steering_mps2_mean"])
    assert out["meta"]["seeds"] == seeds.benchmark_seeds(2)
    md = (d / "b.md").read_text()
    assert md.startswith("| SS | heading [deg] |") and md.count("\n") == 4
    assert os.path.getsize(d / "b.png") > 5000


def test_model_cell_is_the_evaluator_run(model_path):
    from baselines.evaluate import evaluate
    from hydrofoil_env.constants import DEG, KNOT

    cell = benchmark.make_cells(model=model_path, sea_states=[3], headings=[0], n_seeds=1, duration_s=20,
                                warmup_s=5, controllers=["model"])[0]
    assert cell["sb3_control"] == "residual" and cell["seed"] == seeds.BENCHMARK_BASE
    # the model's metadata sets the simulation: today's env defaults (hydrofoil-train wrote them)
    assert (cell["dt"], cell["n_components"], cell["sea_sampling"]) == (0.025, 100, "call")
    got = benchmark.run_cell(cell)
    fly = dict(dt=0.025, n_components=100, sea_sampling="call")
    ref = evaluate(model_path, sea="spectral", sea_state=3, heading=0 * DEG, speed=40 * KNOT, duration=20,
                   warmup=5, seed=seeds.BENCHMARK_BASE, sb3_control="residual", **fly).metrics
    assert got["rms_accel_steering_mps2"] == ref["rms_accel_steering_mps2"]
    with pytest.warns(UserWarning, match="control: model 'residual', env 'direct'"):
        direct = evaluate(model_path, sea="spectral", sea_state=3, duration=20, warmup=5, seed=seeds.BENCHMARK_BASE,
                          sb3_control="direct", **fly).metrics
    assert direct["rms_accel_steering_mps2"] != got["rms_accel_steering_mps2"]


def test_every_controller_of_a_grid_flies_the_models_foil_model(model_path, tmp_path):
    """The ACS beside a model flies the model's physics: a format-1 model's (no downwash delay, no wave inertia)."""
    import zipfile

    from baselines.policy_io import HYDRO_BEFORE_FORMAT_2, POLICY_MEMBER, embed_metadata
    from hydrofoil_env.craft.params import hydro_record, ref70

    today = hydro_record(ref70().hydro)
    with zipfile.ZipFile(model_path) as z:
        meta = json.loads(z.read(POLICY_MEMBER))
    assert meta["env"]["hydro"] == today
    old = {**meta, "format": 1, "env": {k: v for k, v in meta["env"].items() if k != "hydro"}}
    path = tmp_path / "old.zip"  # no config.json beside it: the .zip's metadata speaks
    path.write_bytes(embed_metadata(open(model_path, "rb").read(), old))
    grid = dict(sea_states=[3], headings=[0], n_seeds=1, duration_s=20, warmup_s=5)
    cells = benchmark.make_cells(model=str(path), controllers=["acs", "model"], **grid)
    assert [c["hydro"] for c in cells] == [{**today, **HYDRO_BEFORE_FORMAT_2}] * 2
    assert benchmark.make_cells(model=None, controllers=["acs"], **grid)[0]["hydro"] == today


def test_training_writes_the_policy_metadata(model_path):
    import zipfile

    from baselines.policy_io import POLICY_MEMBER, read_policy_info

    run = os.path.dirname(model_path)
    cfg = json.loads(open(os.path.join(run, "config.json"), encoding="utf-8").read())
    for name in ("final_model.zip", "checkpoint.zip"):
        with zipfile.ZipFile(os.path.join(run, name)) as z:
            assert json.loads(z.read(POLICY_MEMBER)) == cfg["policy"]
    env = cfg["policy"]["env"]
    assert env["control"] == "residual" and env["physics_dt"] == 0.025 and env["sea_sampling"] == "call"
    assert read_policy_info(model_path).source == "zip+config.json"


def test_cells_are_picklable_and_cached(model_path, tmp_path, monkeypatch):
    cells = benchmark.make_cells(model=model_path, sea_states=["2"], headings=[90], n_seeds=1, duration_s=20,
                                 warmup_s=5, controllers=["acs", "model"])
    assert pickle.loads(pickle.dumps(benchmark.run_cell)) is benchmark.run_cell
    assert json.loads(json.dumps(cells)) == cells
    first = benchmark.run_cells(cells, map_fn=lambda f, xs: [f(x) for x in xs], cache_dir=str(tmp_path))
    assert [r["controller"] for r in first] == ["acs", "model"]

    def boom(cell):
        raise AssertionError("cache miss")

    monkeypatch.setattr("agents.benchmark_cells.run_cell", boom)
    assert benchmark.run_cells(cells, cache_dir=str(tmp_path)) == first


@pytest.mark.parametrize(("argv", "needle"), [
    (["--seeds", "0"], "--seeds"),
    (["--seeds", "1001"], "--seeds"),
    (["--duration-s", "5"], "--duration-s"),
    (["--sea-states", "12"], "--sea-states"),
    (["--headings", "400"], "--headings"),
    (["--controllers", "pid"], "--controllers"),
    (["--controllers", "acs", "acs"], "--controllers"),
    (["--sea", "calm"], "--sea"),
    (["--speed-kn", "60"], "--speed-kn"),
    (["--sea-ramp-s", "-1"], "--sea-ramp-s"),
    (["--model", "/no/such/model.zip"], "--model"),
])
def test_bad_arguments_name_the_parameter(model_path, capsys, argv, needle):
    base = [] if "--model" in argv else ["--model", model_path]
    with pytest.raises(SystemExit) as exc:
        benchmark.main([*base, *argv, "--no-progress"])
    assert exc.value.code == 2
    assert needle in capsys.readouterr().err
