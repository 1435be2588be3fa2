"""Saved-policy metadata: round trip, legacy fallback, mismatch warnings, bad files refused before unpickling."""

import json
import warnings
import zipfile

import gymnasium as gym
import pytest

sb3 = pytest.importorskip("stable_baselines3")

from spaces_env import SpacesOnlyEnv  # noqa: E402

from baselines import cli_eval, policy_io  # noqa: E402
from baselines.policy_io import (  # noqa: E402
    HYDRO_BEFORE_FORMAT_2,
    POLICY_MEMBER,
    LegacyPolicyWarning,
    PolicyEnvMismatchWarning,
    PolicyFileError,
    load_policy,
    make_metadata,
    read_policy_info,
)
from hydrofoil_env.craft.params import hydro_record, ref70  # noqa: E402

SHIPPED = "agents/policies/ppo_residual_ss345/best_model.zip"
HYDRO = hydro_record(ref70().hydro)  # today's foil model: the downwash delay and wave inertia on
HYDRO_FORMAT_1 = {**HYDRO, **HYDRO_BEFORE_FORMAT_2}
TRAINED_AS = {"control": "residual", "residual_scale": 0.3, "physics_dt": 0.01, "n_components": 64,
              "sea_sampling": "step"}




def _save(path, metadata=None):
    """An untrained PPO saved as hydrofoil-train saves it (agents.atomic.save_model_atomic)."""
    from agents.atomic import save_model_atomic

    model = sb3.PPO("MlpPolicy", SpacesOnlyEnv(), n_steps=8, batch_size=8, seed=0, device="cpu")
    save_model_atomic(model, str(path), metadata)
    return str(path)


@pytest.fixture(scope="module")
def saved(tmp_path_factory):
    d = tmp_path_factory.mktemp("policy")
    return _save(d / "model.zip", make_metadata(algo="ppo", env_kwargs=TRAINED_AS))


@pytest.fixture
def no_unpickling(monkeypatch):
    """Any SB3 load (unpickling) or flight fails the test."""
    def boom(*a, **k):
        raise AssertionError("unpickled or flown before the metadata check")

    for name in ("PPO", "SAC", "TD3", "A2C", "DDPG"):
        monkeypatch.setattr(getattr(sb3, name), "load", boom)
    monkeypatch.setattr("baselines.evaluate.simulate", boom)
    monkeypatch.setattr("agents.benchmark_cells.run_cell", boom)


def test_round_trip_returns_the_policy_and_its_env_kwargs(saved):
    with zipfile.ZipFile(saved) as z:
        member = json.loads(z.read(POLICY_MEMBER))
    assert member["env"]["physics_dt"] == 0.01 and member["observation"]["layout_version"] == 1
    assert member["format"] == 2 and member["env"]["hydro"] == HYDRO
    policy, env_kwargs = load_policy(saved)
    assert isinstance(policy, sb3.PPO)
    assert env_kwargs == {**TRAINED_AS, "agent_hz": 20.0, "acs_tuning": "default", "sensor_noise": False,
                          "craft": "ref70", "hydro": HYDRO}
    info = read_policy_info(saved)
    assert info.source == "zip" and info.algo == "ppo" and info.assumed == ()
    assert info.evaluate_kwargs() == {"sb3_control": "residual", "residual_scale": 0.3, "dt": 0.01,
                                      "n_components": 64, "sea_sampling": "step", "acs_tuning": "default",
                                      "control_dt": 0.05, "hydro": HYDRO}
    env = gym.make("hydrofoil_env/Seakeeping-v0", **env_kwargs)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert policy_io.check_env(info, env) == []
    obs, _ = env.reset(seed=0)
    action, _ = policy.predict(obs, deterministic=True)
    assert action.shape == (4,)


def test_mismatched_env_warns_with_the_difference(saved):
    info = read_policy_info(saved)
    env = gym.make("hydrofoil_env/Seakeeping-v0")  # the defaults: direct control, 0.025 s, 100 components, "call"
    with pytest.warns(PolicyEnvMismatchWarning, match="control: model 'residual', env 'direct'") as rec:
        diff = policy_io.check_env(info, env)
    assert "physics_dt: model 0.01, env 0.025" in diff and any(d.startswith("sea_sampling") for d in diff)
    assert "residual_scale: model 0.3, env 0.25" in str(rec[0].message)


def test_evaluator_warns_when_it_flies_a_model_otherwise(saved):
    from baselines.evaluate import evaluate

    with pytest.warns(PolicyEnvMismatchWarning, match="control: model 'residual', env 'direct'"):
        evaluate(saved, sea="calm", duration=2.0, warmup=0.5, dt=0.01, sb3_control="direct", residual_scale=0.3,
                 n_components=64)


def test_format_1_models_fly_the_foil_model_of_their_time(tmp_path):
    """Format 1 predates ``hydro``: the downwash delay and wave inertia were off, and the model says so."""
    meta = make_metadata(algo="ppo", env_kwargs=TRAINED_AS)
    assert HYDRO_BEFORE_FORMAT_2 == {"downwash_delay": False, "wave_inertia": False} != {
        k: HYDRO[k] for k in HYDRO_BEFORE_FORMAT_2}
    old = {**meta, "format": 1, "env": {k: v for k, v in meta["env"].items() if k != "hydro"}}
    info = read_policy_info(_save(tmp_path / "old.zip", old))
    assert info.env["hydro"] == HYDRO_FORMAT_1 and info.evaluate_kwargs()["hydro"] == HYDRO_FORMAT_1
    with pytest.warns(PolicyEnvMismatchWarning, match="hydro.downwash_delay: model False, env True") as rec:
        policy_io.check_env(info, gym.make("hydrofoil_env/Seakeeping-v0", **{**info.env_kwargs, "hydro": None}))
    assert "hydro.wave_inertia: model False, env True" in str(rec[0].message)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert policy_io.check_env(info, gym.make("hydrofoil_env/Seakeeping-v0", **info.env_kwargs)) == []
    new = {**old, "format": 2}  # format 2 must say
    with pytest.raises(PolicyFileError, match=r"must record every 'hydro' option; missing \(all\)"):
        read_policy_info(_save(tmp_path / "new.zip", new))
    bad = {**meta, "env": {**meta["env"], "hydro": {**meta["env"]["hydro"], "wave_inertia": "yes"}}}
    with pytest.raises(PolicyFileError, match="wave_inertia must be True or False"):
        read_policy_info(_save(tmp_path / "bad.zip", bad))


def _old(meta):
    """``meta`` as format 1 wrote it (no ``hydro``)."""
    return {**meta, "format": 1, "env": {k: v for k, v in meta["env"].items() if k != "hydro"}}


def test_format_1_craft_file_flies_the_keys_it_sets(tmp_path):
    """A format-1 model on a craft file that set downwash_delay flew it; a key the file lacks was off then."""
    from hydrofoil_env.craft.craft_file import shipped_craft_path

    text = shipped_craft_path("ref70").read_text(encoding="utf-8")
    line = next(ln for ln in text.splitlines() if ln.startswith("wave_inertia"))
    craft = tmp_path / "no_inertia_key.toml"
    craft.write_text(text.replace(line + "\n", ""), encoding="utf-8")
    meta = make_metadata(algo="ppo", env_kwargs={**TRAINED_AS, "craft": str(craft)})
    info = read_policy_info(_save(tmp_path / "old.zip", _old(meta)))
    assert info.env["hydro"]["downwash_delay"] is True and info.env["hydro"]["wave_inertia"] is False
    assert policy_io.format1_hydro(str(craft)) == {"wave_inertia": False}
    assert policy_io.format1_hydro("ref70") == HYDRO_BEFORE_FORMAT_2
    partial = {**meta, "env": {**meta["env"], "hydro": {"wave_inertia": False}}}
    with pytest.raises(PolicyFileError, match="must record every 'hydro' option; missing cl_max"):
        read_policy_info(_save(tmp_path / "partial.zip", partial))


def test_format_1_shipped_or_changed_craft_files_read_as_the_old_defaults(tmp_path):
    """The shipped data files set both keys false then (true now); a file edited since says nothing of then."""
    from hydrofoil_env.craft.craft_file import shipped_craft_path

    shipped = str(shipped_craft_path("ref70"))
    assert policy_io.format1_hydro(shipped) == HYDRO_BEFORE_FORMAT_2
    own = tmp_path / "own.toml"
    own.write_text(shipped_craft_path("ref70").read_text(encoding="utf-8"), encoding="utf-8")
    assert policy_io.format1_hydro(str(own)) == {}  # sets both keys: flown as it says
    assert policy_io.format1_hydro(str(own), sha256="0" * 64) == HYDRO_BEFORE_FORMAT_2  # not the file trained on
    bad = tmp_path / "bad.toml"
    bad.write_text("hydro = 3\n", encoding="utf-8")
    assert policy_io.format1_hydro(str(bad)) == HYDRO_BEFORE_FORMAT_2


def _craft_file(tmp_path, name, **replace):
    """The shipped REF-70 file with ``key = value`` lines replaced."""
    from hydrofoil_env.craft.craft_file import shipped_craft_path

    lines = shipped_craft_path("ref70").read_text(encoding="utf-8").splitlines()
    for key, value in replace.items():
        lines = [f"{key} = {value}" if ln.split("=")[0].strip() == key else ln for ln in lines]
    path = tmp_path / name
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return str(path)


def test_a_craft_file_model_flown_on_ref70_keeps_ref70s_foils(tmp_path):
    """No --craft flies REF-70: only the options that choose the foil model come from a craft-file model."""
    from agents import benchmark

    grippy = _craft_file(tmp_path, "grippy.toml", cl_max="1.2")
    path = _save(tmp_path / "m.zip", make_metadata(algo="ppo", env_kwargs={**TRAINED_AS, "craft": grippy}))
    info = read_policy_info(path)
    assert info.env["hydro"]["cl_max"] == 1.2
    assert policy_io.model_hydro(info, grippy)["cl_max"] == 1.2
    assert "cl_max" not in policy_io.model_hydro(info, None) and "cl_max" not in policy_io.model_hydro(info, "ref70")
    grid = dict(sea_states=[3], headings=[0], n_seeds=1, duration_s=20, warmup_s=5, controllers=["acs", "model"])
    with pytest.warns(PolicyEnvMismatchWarning, match="craft: model"):
        cells = benchmark.make_cells(model=path, **grid)
    assert [c["hydro"]["cl_max"] for c in cells] == [0.9, 0.9]
    with warnings.catch_warnings():
        warnings.simplefilter("error", PolicyEnvMismatchWarning)
        cells = benchmark.make_cells(model=path, craft=grippy, **grid)
    assert [c["hydro"]["cl_max"] for c in cells] == [1.2, 1.2]
    args = cli_eval.build_parser().parse_args(["--controller", path, "--sea", "calm", "--duration-s", "5"])
    with pytest.warns(PolicyEnvMismatchWarning, match="craft: model"):
        cli_eval._validate(args)
    assert "cl_max" not in args.hydro


def test_hydro_option_parsing():
    from hydrofoil_env.cli.options import parse_hydro_arg

    args = cli_eval.build_parser().parse_args(["--hydro", "cl_max=1.0", "--hydro", "wave_inertia=false"])
    assert parse_hydro_arg(args.hydro) == {"cl_max": 1.0, "wave_inertia": False}  # repeats accumulate
    for bad, msg in ((["cl_max=1", "cl_max=2"], "cl_max is given twice"), (["cl_max"], "KEY=VALUE"),
                     (["wave_inertia=1"], "wave_inertia must be true or false"), (["nope=1"], "unknown"),
                     (["cl_max=x"], "cl_max must be a number")):
        with pytest.raises(ValueError, match=msg):
            parse_hydro_arg(bad)


def test_hydro_values_are_plain_and_checked():
    import numpy as np

    from hydrofoil_env.craft.params import hydro_record, with_hydro

    rec = hydro_record(with_hydro(ref70(), {"cl_max": np.float32(0.95), "wave_inertia": np.bool_(False),
                                           "downwash": 0}).hydro)
    json.dumps(rec)  # plain Python values
    assert type(rec["cl_max"]) is float and type(rec["downwash"]) is float and rec["wave_inertia"] is False
    for bad in ({"cl_max": True}, {"cl_max": "0.8"}, {"cl_max": 10**400}, {"cl_max": np.ones(2)}):
        with pytest.raises(ValueError, match="hydro: HydroParams.cl_max must be a"):
            with_hydro(ref70(), bad)


def test_another_craft_keeps_its_own_foils(tmp_path):
    """On another --craft only the options that choose the foil model come from the model."""
    info = read_policy_info(_save(tmp_path / "old.zip", _old(make_metadata(algo="ppo", env_kwargs=TRAINED_AS))))
    assert policy_io.model_hydro(info, None) == HYDRO_FORMAT_1 == policy_io.model_hydro(info, "ref70")
    assert policy_io.model_hydro(info, "ref70_canard") == {"lift_lag_chords": 0.0, "unsteady_lift": "quasi_steady",
                                                            **HYDRO_BEFORE_FORMAT_2}
    canard = make_metadata(algo="ppo", env_kwargs={**TRAINED_AS, "craft": "ref70_canard"})
    with pytest.warns(LegacyPolicyWarning, match="canard's own 11 m station"):
        read_policy_info(_save(tmp_path / "canard.zip", _old(canard)))
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        read_policy_info(_save(tmp_path / "canard2.zip", canard))  # format 2: flown as recorded, no warning


def test_hydrofoil_eval_hydro_adds_to_the_models_and_is_checked_on_the_craft(tmp_path, capsys):
    old = _save(tmp_path / "old.zip", _old(make_metadata(algo="ppo", env_kwargs=TRAINED_AS)))
    args = cli_eval.build_parser().parse_args(["--controller", old, "--sea", "calm", "--duration-s", "5",
                                               "--hydro", "cl_max=0.95"])
    with pytest.warns(PolicyEnvMismatchWarning, match="hydro.cl_max: model 0.9, env 0.95"):
        cli_eval._validate(args)
    assert args.hydro == {**HYDRO_FORMAT_1, "cl_max": 0.95}
    (kw,) = cli_eval._grid(args)
    assert kw["hydro"] == args.hydro
    from hydrofoil_env.craft.craft_file import shipped_craft_path

    text = shipped_craft_path("ref70").read_text(encoding="utf-8")
    lag = tmp_path / "lag.toml"
    lag.write_text(text.replace("lift_lag_chords = 0.0", "lift_lag_chords = 2.0").replace(
        'unsteady_lift = "quasi_steady"', 'unsteady_lift = "lag"'), encoding="utf-8")
    with pytest.raises(SystemExit) as exc:
        cli_eval.main(["--craft", str(lag), "--hydro", "unsteady_lift=sears", "--duration-s", "5", "--no-progress"])
    assert exc.value.code == 2 and "--hydro: HydroParams.unsteady_lift='sears' replaces the lag" in (
        capsys.readouterr().err)
    # and what that craft allows is allowed, though REF-70 (lift_lag_chords 0) would refuse it
    chords = tmp_path / "chords.toml"
    chords.write_text(text.replace("lift_lag_chords = 0.0", "lift_lag_chords = 2.0"), encoding="utf-8")
    args = cli_eval.build_parser().parse_args(["--craft", str(chords), "--hydro", "unsteady_lift=lag", "--sea",
                                               "calm", "--duration-s", "5"])
    cli_eval._validate(args)
    assert args.hydro == {"unsteady_lift": "lag"}
    with pytest.raises(SystemExit) as exc:
        cli_eval.main(["--hydro", "unsteady_lift=lag", "--duration-s", "5", "--no-progress"])
    assert exc.value.code == 2 and "--hydro: HydroParams.unsteady_lift='lag' needs" in capsys.readouterr().err


@pytest.mark.parametrize("folder", ["ppo_residual_ss345", "ppo_residual_mirror_ss2345", "sac_residual_ss2345",
                                    "td3_residual_ss2345"])
def test_shipped_policies_fly_the_foil_model_they_were_trained_in(folder):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", LegacyPolicyWarning)
        info = read_policy_info(f"agents/policies/{folder}/best_model.zip")
    assert info.env["hydro"] == HYDRO_FORMAT_1


def test_shipped_policy_falls_back_with_a_warning():
    with pytest.warns(LegacyPolicyWarning, match=r"physics_dt \(assumed 0.01\)"):
        info = read_policy_info(SHIPPED)
    assert info.source == "legacy config.json" and info.algo == "ppo"
    assert info.env["control"] == "residual" and info.env["residual_scale"] == 0.25
    assert {"physics_dt", "n_components", "sea_sampling"} <= set(info.assumed)
    assert info.evaluate_kwargs()["dt"] == 0.01


def test_hydrofoil_eval_flies_a_model_as_its_metadata_says(saved):
    args = cli_eval.build_parser().parse_args(["--controller", saved, "--sea", "calm", "--duration-s", "5"])
    cli_eval._validate(args)
    (kw,) = cli_eval._grid(args)
    assert (kw["sb3_control"], kw["dt"], kw["n_components"], kw["sea_sampling"], kw["residual_scale"]) == (
        "residual", 0.01, 64, "step", 0.3)
    args = cli_eval.build_parser().parse_args(["--controller", saved, "--dt", "0.025", "--duration-s", "5"])
    with pytest.warns(PolicyEnvMismatchWarning, match="physics_dt: model 0.01, env 0.025"):
        cli_eval._validate(args)


def _bad_files(tmp_path, saved):
    """(path, message) pairs: each must be refused before anything is unpickled."""
    import shutil

    out = []
    p = tmp_path / "text.zip"
    p.write_text("not a model")
    out.append((p, "not a zip archive"))
    p = tmp_path / "other.zip"
    with zipfile.ZipFile(p, "w") as z:
        z.writestr("hello.txt", "hi")
    out.append((p, "not a stable-baselines3 model"))
    for name, cfg, msg in (
        ("mismatch", {"policy": {**make_metadata(algo="ppo", env_kwargs={**TRAINED_AS, "control": "direct"})}},
         "does not match the model"),
        ("legacy_mismatch", {"control": "direct", "env_kwargs": {}}, "control 'residual' vs 'direct'"),
        ("not_json", "{not json", "not valid JSON"),
        ("other_algo", {"policy": make_metadata(algo="sac", env_kwargs=TRAINED_AS)}, "algo 'ppo' vs 'sac'"),
        ("bad_setting", {"control": "sideways"}, "control"),
    ):
        d = tmp_path / name
        d.mkdir()
        shutil.copy(saved, d / "model.zip")
        (d / "config.json").write_text(cfg if isinstance(cfg, str) else json.dumps(cfg))
        out.append((d / "model.zip", msg))
    d = tmp_path / "legacy_sac"  # a pre-metadata config.json from a SAC run beside a PPO model
    d.mkdir()
    _save(d / "model.zip")
    (d / "config.json").write_text(json.dumps({"algo": "sac", "control": "residual", "env_kwargs": {}}))
    out.append((d / "model.zip", "policy class is one of ppo/a2c"))
    meta = make_metadata(algo="ppo", env_kwargs=TRAINED_AS)
    meta["observation"]["layout_version"] = 99
    out.append((_save(tmp_path / "layout.zip", meta), "observation layout version 99"))
    return out


def test_bad_model_files_are_refused_before_unpickling(tmp_path, saved, no_unpickling):
    for path, msg in _bad_files(tmp_path, saved):
        with pytest.raises(PolicyFileError, match=msg):
            load_policy(path)


def test_console_scripts_refuse_them_before_any_flight(tmp_path, saved, no_unpickling, capsys):
    from agents import benchmark

    for path, msg in _bad_files(tmp_path, saved)[:3]:
        for main, flag in ((cli_eval.main, "--controller"), (benchmark.main, "--model")):
            with pytest.raises(SystemExit) as exc:
                main([flag, str(path), "--duration-s", "20", "--no-progress"])
            assert exc.value.code == 2
            err = capsys.readouterr().err
            assert msg in err and "Traceback" not in err


def test_bare_sb3_model_needs_a_control_mode(tmp_path, capsys):
    bare = _save(tmp_path / "bare.zip")
    info = read_policy_info(bare)
    assert info.source == "none" and info.env == {} and info.algo == "ppo"
    with pytest.raises(SystemExit):
        cli_eval.main(["--controller", bare, "--sea", "calm", "--duration-s", "5", "--no-progress"])
    assert "--sb3-control is needed" in capsys.readouterr().err


@pytest.mark.parametrize("folder, algo", [("sac_residual_ss2345", "sac"), ("td3_residual_ss2345", "td3")])
def test_shipped_off_policy_models_carry_their_settings(folder, algo):
    """The algorithms-table policies: metadata read without unpickling, then one loader gives policy and env."""
    import numpy as np

    path = f"agents/policies/{folder}/best_model.zip"
    info = read_policy_info(path)
    assert (info.algo, info.source, info.assumed) == (algo, "zip+config.json", ())
    assert info.env["control"] == "residual" and info.env["physics_dt"] == 0.025 and info.env["n_components"] == 100
    policy, env_kwargs = load_policy(path)
    env = gym.make("hydrofoil_env/Seakeeping-v0", sea_state=3, **env_kwargs)
    obs, _ = env.reset(seed=5)
    action, _ = policy.predict(obs, deterministic=True)
    assert env.action_space.contains(np.asarray(action, dtype=np.float32))
    assert np.isfinite(env.step(action)[1])
