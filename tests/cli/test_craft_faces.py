"""``--craft FILE_OR_NAME`` in every face that flies the craft, and ``hydrofoil-craft plot`` (issue 20).

A bad craft file is refused with exit 2 in one line before any flight (the flight entry points are
monkeypatched to fail the test if reached, and no output folder is made); the exported REF-70 file
flies exactly like the default in hydrofoil-operability and hydrofoil-benchmark, while the canard
variant does not; hydrofoil-train records the file (path, SHA-256, text) in its config and policy
metadata and refuses to resume once the file changed.
"""

import json
import struct
import time

import pytest

from hydrofoil_env.cli import craft as craft_cli
from hydrofoil_env.cli.options import CRAFT_HELP
from hydrofoil_env.craft.craft_file import shipped_craft_path

BAD_LINE = "[[foils]] #1 'fwd_port': n_strips must be an integer in [5, 64], got 3"


def _no_flight(*_args, **_kwargs):
    raise AssertionError("the work started before --craft was checked")


@pytest.fixture
def bad_file(tmp_path):
    path = tmp_path / "bad.toml"
    path.write_text(shipped_craft_path("ref70").read_text(encoding="utf-8").replace("n_strips = 5", "n_strips = 3"),
                    encoding="utf-8")
    return path


@pytest.fixture
def exported(tmp_path):
    path = tmp_path / "r70.toml"
    assert craft_cli.main(["export", "ref70", "--out", str(path)]) == 0
    return path


def _exit(main, argv, capsys):
    t0 = time.perf_counter()
    try:
        rc = main(argv)
    except SystemExit as exc:
        rc = exc.code
    out, err = capsys.readouterr()
    return rc, out, err, time.perf_counter() - t0


def _eval(monkeypatch):
    import baselines.cli_eval as m

    monkeypatch.setattr(m, "run_grid", _no_flight)
    return m.main, ["--controller", "acs", "--duration-s", "20", "--no-progress", "--workers", "1"]


def _benchmark(monkeypatch):
    from agents import benchmark as m

    monkeypatch.setattr(m, "run_cells", _no_flight)
    return m.main, ["--controllers", "acs", "none", "--sea-states", "3", "--headings", "0", "--seeds", "1",
                    "--duration-s", "20", "--no-progress", "--workers", "1"]


def _superpose(monkeypatch):
    from baselines import superpose as m

    monkeypatch.setattr(m, "run_cells_from_args", _no_flight)
    return m.main, ["--no-progress"]


def _operability(monkeypatch):
    from baselines import operability as m

    monkeypatch.setattr(m, "run_cells", _no_flight)
    return m.main, ["--sea-state", "3", "--heading-deg", "0", "--seeds", "1", "--duration-s", "10", "--no-progress",
                    "--workers", "1"]


FACES = {"hydrofoil-eval": _eval, "hydrofoil-benchmark": _benchmark, "hydrofoil-superpose": _superpose,
         "hydrofoil-operability": _operability}


@pytest.mark.parametrize("prog", list(FACES))
def test_bad_craft_file_exits_2_in_one_line_before_any_flight(prog, monkeypatch, capsys, bad_file, tmp_path):
    main, argv = FACES[prog](monkeypatch)
    out_json = tmp_path / "new" / "out.json"
    rc, out, err, wall = _exit(main, argv + ["--craft", str(bad_file), "--json", str(out_json)], capsys)
    assert rc == 2 and out == ""
    assert err == f"{prog}: error: --craft: {bad_file}: {BAD_LINE}\n"
    assert not out_json.parent.exists()  # refused before the output paths were made
    assert wall < 5.0


@pytest.mark.parametrize("prog", list(FACES))
def test_craft_that_is_neither_a_name_nor_a_file_is_a_usage_error(prog, monkeypatch, capsys):
    main, argv = FACES[prog](monkeypatch)
    rc, _, err, _ = _exit(main, argv + ["--craft", "ref71"], capsys)
    assert rc == 2 and "--craft must be a shipped craft name (ref70, ref70_canard)" in err and "Traceback" not in err


def test_every_face_has_the_same_craft_option():
    from agents.benchmark import build_parser as benchmark_parser
    from agents.train import build_parser as train_parser
    from baselines.cli_eval import build_parser as eval_parser
    from baselines.operability import build_parser as operability_parser
    from baselines.superpose import build_parser as superpose_parser

    for build in (eval_parser, benchmark_parser, superpose_parser, operability_parser, train_parser):
        (action,) = [a for a in build()._actions if "--craft" in a.option_strings]
        assert (action.default, action.metavar, action.help) == (None, "FILE_OR_NAME", CRAFT_HELP), build


# ---- the exported REF-70 file flies like the default; the canard does not ------------------------------------

_OP = ["--sea-state", "3", "--heading-deg", "0", "--seeds", "1", "--duration-s", "10", "--n-components", "20",
       "--workers", "1", "--no-progress"]


def test_operability_exported_ref70_gives_the_default_numbers(capsys, tmp_path, exported):
    from baselines import operability

    docs = {}
    for tag, extra in (("default", []), ("file", ["--craft", str(exported)]), ("canard", ["--craft", "ref70_canard"])):
        assert operability.main(_OP + extra + ["--json", str(tmp_path / f"{tag}.json")]) == 0
        docs[tag] = json.loads((tmp_path / f"{tag}.json").read_text())
    capsys.readouterr()
    settings = dict(docs["file"]["settings"])
    assert settings.pop("craft") == str(exported) and settings.pop("craft_name") == "REF-70"
    assert settings.pop("acs_design") == "ref70" and docs["canard"]["settings"]["acs_design"] == "designed"
    assert settings == docs["default"]["settings"] and "craft" not in docs["default"]["settings"]
    assert docs["canard"]["settings"]["craft_name"] == "REF-70-canard"
    assert docs["file"]["cells"] == docs["default"]["cells"]  # every value of every seed, exactly
    assert docs["file"]["operability"] == docs["default"]["operability"]

    def rms(doc):
        return doc["cells"][0]["runs"][0]["rms_accel_steering_mps2"]

    assert rms(docs["default"]) > 0.0 and rms(docs["canard"]) != rms(docs["default"])


def test_benchmark_exported_ref70_gives_the_default_numbers(capsys, tmp_path, exported):
    from agents import benchmark

    argv = ["--controllers", "acs", "none", "--sea-states", "3", "--headings", "0", "--seeds", "1", "--duration-s",
            "20", "--n-components", "20", "--workers", "1", "--no-progress"]
    docs = {}
    for tag, extra in (("default", []), ("file", ["--craft", str(exported)])):
        assert benchmark.main(argv + extra + ["--json", str(tmp_path / f"{tag}.json")]) == 0
        docs[tag] = json.loads((tmp_path / f"{tag}.json").read_text())
    capsys.readouterr()
    meta = docs["file"]["meta"]
    assert (meta["craft"], meta["craft_name"]) == (str(exported), "REF-70")
    assert len(meta["craft_sha256"]) == 64 and "craft" not in docs["default"]["meta"]

    def runs(doc):
        return [{k: v for k, v in r.items() if k != "cpu_s"} for r in doc["runs"]]

    assert runs(docs["file"]) == runs(docs["default"]) and docs["file"]["rows"] == docs["default"]["rows"]
    assert all(r["foilborne_s"] > 0 for r in docs["default"]["runs"])


def test_superpose_exported_ref70_gives_the_default_numbers(capsys, tmp_path, exported):
    from baselines import superpose

    argv = ["--sea", "spectral", "--heading-deg", "0", "--seed", "1", "--duration-s", "24", "--segment-s", "6",
            "--warmup-s", "2", "--frequencies-hz", "0.8", "1.6", "--settle-s", "5", "--no-linearity-check",
            "--no-progress"]
    docs = {}
    for tag, extra in (("default", []), ("file", ["--craft", str(exported)])):
        assert superpose.main(argv + extra + ["--json", str(tmp_path / f"{tag}.json")]) == 0
        docs[tag] = json.loads((tmp_path / f"{tag}.json").read_text())
        docs[tag]["meta"].pop("wall_time_s")
    capsys.readouterr()
    meta = docs["file"]["meta"]
    assert (meta.pop("craft"), meta.pop("craft_name"), meta.pop("acs_design")) == (str(exported), "REF-70", "ref70")
    assert docs["file"] == docs["default"]
    assert docs["default"]["random_sea"]["rms_accel_steering_ftps2"] > 0.0


def test_benchmark_cells_carry_the_file_hash_and_refuse_an_edited_file(tmp_path, exported):
    from agents import benchmark

    kw = dict(model=None, sea_states=["3"], headings=[0.0], n_seeds=1, duration_s=20.0, controllers=["acs"])
    (plain,) = benchmark.make_cells(**kw)
    (cell,) = benchmark.make_cells(**kw, craft=str(exported))
    assert "craft" not in plain and cell["craft"] == str(exported.resolve())
    assert benchmark._cell_key(cell) != benchmark._cell_key(plain)  # --cache-dir keeps them apart
    exported.write_text(exported.read_text(encoding="utf-8").replace("mass_kg = ", "mass_kg = 1.0e-3 + "),
                        encoding="utf-8")
    with pytest.raises(ValueError, match="changed after the benchmark started"):
        benchmark.run_cell(cell)


# ---- hydrofoil-train: the config and the policy metadata say what the model was trained on -------------------

def test_train_records_the_craft_file(monkeypatch, capsys, tmp_path, exported):
    pytest.importorskip("stable_baselines3")
    from agents import train
    from baselines.policy_io import make_metadata

    calls = []
    monkeypatch.setattr(train, "train", lambda config, run_dir, **kw: calls.append(config) or {
        "num_timesteps": 0, "segments": [{"wall_s": 0.0}], "wall_s_total": 0.0})
    run = tmp_path / "run"
    assert train.main(["--out", str(run), "--timesteps", "64", "--n-envs", "1", "--craft", str(exported)]) == 0
    capsys.readouterr()
    config = json.loads((run / "config.json").read_text())
    craft = config["craft"]
    assert craft["path"] == str(exported.resolve()) and craft["craft_name"] == "REF-70"
    assert craft["text"] == exported.read_text(encoding="utf-8")
    assert config["env_kwargs"]["craft"] == craft["path"]
    assert config["policy"]["env"]["craft"] == craft["path"]
    assert config["policy"]["craft_file"] == {"path": craft["path"], "name": "REF-70", "sha256": craft["sha256"]}
    assert calls and calls[0]["craft"] == craft
    # a default run records no craft key and the shipped name in its metadata, as before
    assert "craft_file" not in make_metadata(algo="ppo", env_kwargs={"control": "residual"})
    # the file edited: --resume refuses (exit 2) before anything is loaded
    (run / "checkpoint.zip").write_bytes(b"not read")
    exported.write_text(exported.read_text(encoding="utf-8").replace("mass_kg = ", "mass_kg = 1.0e-3 + "),
                        encoding="utf-8")
    rc, _, err, _ = _exit(train.main, ["--resume", str(run)], capsys)
    assert rc == 2 and "changed since the run started" in err
    rc, _, err, _ = _exit(train.main, ["--resume", str(run), "--craft", "ref70"], capsys)
    assert rc == 2 and "--craft cannot be changed on --resume" in err


def test_train_bad_craft_file_exits_2_in_one_line(monkeypatch, capsys, tmp_path, bad_file):
    from agents import train

    monkeypatch.setattr(train.hparams, "load_hyperparams", _no_flight)
    monkeypatch.setattr(train, "train", _no_flight)
    run = tmp_path / "new" / "run"
    rc, out, err, _ = _exit(train.main, ["--out", str(run), "--craft", str(bad_file)], capsys)
    assert rc == 2 and out == ""
    assert err == f"hydrofoil-train: error: --craft: {bad_file}: {BAD_LINE}\n"
    assert not run.parent.exists()


def test_policy_metadata_refuses_a_craftparams():
    from baselines.policy_io import make_metadata
    from hydrofoil_env.craft.params import ref70

    with pytest.raises(ValueError, match="not a CraftParams"):
        make_metadata(algo="ppo", env_kwargs={"control": "residual", "craft": ref70()})


# ---- hydrofoil-craft plot --------------------------------------------------------------------------------------

def _png_size(path):
    data = path.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    return struct.unpack(">II", data[16:24])


def test_plot_writes_a_png_with_the_trim_waterline(capsys, tmp_path, exported):
    from hydrofoil_env.craft import build_model
    from hydrofoil_env.craft.craft_file import load_craft
    from hydrofoil_env.sim.trim import trim

    out = tmp_path / "figs" / "r70.png"
    capsys.readouterr()
    rc, stdout, err, _ = _exit(craft_cli.main, ["plot", str(exported), "--out", str(out)], capsys)
    assert rc == 0 and stdout == "" and err == f"hydrofoil-craft: wrote REF-70 to {out}\n"
    w, h = _png_size(out)
    assert w > 800 and h > 600 and out.stat().st_size > 20_000
    params = load_craft(exported)
    res = craft_cli.plot_craft(params, tmp_path / "again.png")
    tr = trim(build_model(params), speed=params.design_speed, depth=params.design_depth)
    assert res["waterline_z_cg_m"] == pytest.approx(tr.keel_clearance + params.hull.keel_z, abs=1e-9)
    assert (res["name"], res["mass_kg"], res["design_speed_kn"]) == ("REF-70", params.mass.mass, pytest.approx(40.0))
    canard = craft_cli.plot_craft("ref70_canard", tmp_path / "canard.png", trim_craft=False)
    assert canard["waterline_z_cg_m"] is None
    assert (tmp_path / "canard.png").read_bytes() != (tmp_path / "again.png").read_bytes()


def test_plot_refuses_a_bad_file_and_a_bad_out(capsys, tmp_path, bad_file):
    out = tmp_path / "new" / "x.png"
    rc, stdout, err, _ = _exit(craft_cli.main, ["plot", str(bad_file), "--out", str(out)], capsys)
    assert rc == 2 and stdout == "" and err == f"hydrofoil-craft: error: {bad_file}: {BAD_LINE}\n"
    assert not out.parent.exists()
    rc, _, err, _ = _exit(craft_cli.main, ["plot", str(tmp_path / "missing.toml"), "--out", str(out)], capsys)
    assert rc == 2 and err.count("\n") == 1 and "missing.toml" in err
    rc, _, err, _ = _exit(craft_cli.main, ["plot", "ref70", "--out", str(tmp_path)], capsys)
    assert rc == 2 and err == f"hydrofoil-craft: error: --out {tmp_path}: is an existing folder, a file name is " \
                              "needed\n"


def test_eval_json_of_a_failed_craft_file_cell_names_the_craft(monkeypatch, capsys, tmp_path, exported):
    """A cell that fails with ``--craft FILE`` is recorded in the JSON (its craft by name), not a crash."""
    from baselines import cli_eval

    def boom(kw):
        raise RuntimeError("solver blew up")

    monkeypatch.setattr(cli_eval, "evaluate", lambda **kw: boom(kw))
    out = tmp_path / "e.json"
    rc = cli_eval.main(["--sea", "calm", "--duration-s", "5", "--craft", str(exported), "--workers", "1",
                        "--no-progress", "--json", str(out)])
    assert rc == 1 and "RuntimeError: solver blew up" in capsys.readouterr().err
    fail = json.loads(out.read_text())["failures"][0]
    assert fail["error_type"] == "RuntimeError" and fail["cell"]["craft"] == "REF-70"
