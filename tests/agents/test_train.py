"""hydrofoil-train: seeded determinism, resume, atomic checkpoints, argument errors (tiny runs, seconds each)."""

import json
import os
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("stable_baselines3")
pytest.importorskip("yaml")

from stable_baselines3 import PPO  # noqa: E402

from agents import hparams, seeds  # noqa: E402
from agents.train import main  # noqa: E402

TINY = ["--n-envs", "2", "--set", "n_steps=64", "--set", "batch_size=64", "--set", "n_epochs=2",
        "--set", "max_episode_steps=60", "--eval-freq", "128", "--n-eval-episodes", "2", "--checkpoint-freq", "128",
        "--no-progress-bar"]


def _train(out, seed=3, timesteps=256, extra=()):
    rc = main(["--algo", "ppo", "--control", "residual", "--sea-state", "4", "--timesteps", str(timesteps),
               "--seed", str(seed), "--out", str(out), *TINY, *extra])
    assert rc == 0
    return out


def _params(path):
    model = PPO.load(path, device="cpu")
    return model, {k: v.detach().numpy().copy() for k, v in model.policy.state_dict().items()}


@pytest.fixture(scope="module")
def run_a(tmp_path_factory):
    return _train(tmp_path_factory.mktemp("a") / "run")


def test_same_seed_gives_identical_parameters_and_returns(run_a, tmp_path):
    run_b = _train(tmp_path / "run")
    _, pa = _params(os.path.join(run_a, "final_model.zip"))
    _, pb = _params(os.path.join(run_b, "final_model.zip"))
    assert pa.keys() == pb.keys()
    for k in pa:
        np.testing.assert_array_equal(pa[k], pb[k], err_msg=k)
    ea = json.loads(Path(run_a, "evaluations.json").read_text())
    eb = json.loads(Path(run_b, "evaluations.json").read_text())
    assert [e["mean_reward"] for e in ea] == [e["mean_reward"] for e in eb]
    assert [e["timesteps"] for e in ea] == [128, 256]
    ma = Path(run_a, "monitor", "segment00.monitor.csv").read_text().splitlines()[2:]
    mb = Path(run_b, "monitor", "segment00.monitor.csv").read_text().splitlines()[2:]
    assert [r.split(",")[:2] for r in ma] == [r.split(",")[:2] for r in mb] and len(ma) >= 4


def test_other_seed_gives_other_parameters(run_a, tmp_path):
    run_c = _train(tmp_path / "run", seed=4)
    _, pa = _params(os.path.join(run_a, "final_model.zip"))
    _, pc = _params(os.path.join(run_c, "final_model.zip"))
    assert any(not np.array_equal(pa[k], pc[k]) for k in pa)


def test_run_directory_records_config_seeds_versions(run_a):
    cfg = json.loads(Path(run_a, "config.json").read_text())
    assert cfg["algo"] == "ppo" and cfg["control"] == "residual" and cfg["seed"] == 3
    assert cfg["hyperparams"]["n_steps"] == 64 and cfg["max_episode_steps"] == 60
    assert cfg["seeds"]["train"] == [3000, 3001] and cfg["seeds"]["eval"] == [seeds.EVAL_BASE + 3000,
                                                                               seeds.EVAL_BASE + 3001]
    assert cfg["versions"]["stable-baselines3"] and cfg["versions"]["torch"]
    assert "commit" in cfg["git"]
    for name in ("best_model.zip", "checkpoint.zip", "final_model.zip", "run_state.json", "training_curve.png",
                 "eval_acs_reference.json"):
        assert os.path.isfile(os.path.join(run_a, name)), name
    assert os.path.isdir(os.path.join(run_a, "tb")) and os.listdir(os.path.join(run_a, "tb"))
    assert not [f for f in os.listdir(run_a) if f.endswith(".tmp")]


def test_seed_ranges_are_disjoint():
    train_hi = seeds.train_seed(seeds.MAX_RUN_SEED) + seeds.MAX_STREAMS - 1
    eval_lo, eval_hi = seeds.eval_seed(0), seeds.eval_seed(seeds.MAX_RUN_SEED) + seeds.MAX_STREAMS - 1
    bench = seeds.benchmark_seeds(seeds.MAX_STREAMS)
    assert train_hi < eval_lo and eval_hi < min(bench)


def test_resume_continues_step_count(tmp_path):
    run = _train(tmp_path / "run", timesteps=128)
    assert PPO.load(os.path.join(run, "checkpoint.zip"), device="cpu").num_timesteps == 128
    assert main(["--resume", str(run), "--timesteps", "384", "--no-progress-bar"]) == 0
    state = json.loads(Path(run, "run_state.json").read_text())
    assert state["num_timesteps"] == 384
    assert [(s["start_timesteps"], s["end_timesteps"]) for s in state["segments"]] == [(0, 128), (128, 384)]
    assert PPO.load(os.path.join(run, "checkpoint.zip"), device="cpu").num_timesteps == 384
    hist = json.loads(Path(run, "evaluations.json").read_text())
    assert [h["timesteps"] for h in hist] == [128, 256, 384]
    assert os.path.isfile(os.path.join(run, "monitor", "segment01.monitor.csv"))
    assert json.loads(Path(run, "config.json").read_text())["timesteps"] == 384


def test_resume_keeps_the_foil_model_the_run_was_trained_in(tmp_path):
    """A run saved before metadata format 2 resumes in its own physics, not in today's default foil model."""
    from baselines.policy_io import HYDRO_BEFORE_FORMAT_2, read_policy_info
    from hydrofoil_env.envs.mdp import make_config

    run = _train(tmp_path / "run", timesteps=128)
    path = Path(run, "config.json")
    cfg = json.loads(path.read_text())
    assert "hydro" not in cfg["env_kwargs"] and cfg["policy"]["format"] == 2
    cfg["policy"] = {**cfg["policy"], "format": 1,
                     "env": {k: v for k, v in cfg["policy"]["env"].items() if k != "hydro"}}  # as before format 2
    path.write_text(json.dumps(cfg))
    assert main(["--resume", str(run), "--timesteps", "192", "--no-progress-bar"]) == 0
    cfg = json.loads(path.read_text())
    assert cfg["env_kwargs"]["hydro"] == HYDRO_BEFORE_FORMAT_2
    flown = make_config(**{k: tuple(v) if isinstance(v, list) else v for k, v in cfg["env_kwargs"].items()}).hydro
    info = read_policy_info(os.path.join(run, "checkpoint.zip"))
    assert info.env["hydro"] == flown and not flown["downwash_delay"] and not flown["wave_inertia"]


@pytest.mark.parametrize("algo", ["sac", "td3"])
def test_off_policy_runs_and_resumes_with_replay_buffer(tmp_path, algo):
    out = tmp_path / "run"
    common = ["--set", "learning_starts=32", "--set", "batch_size=32", "--set", "max_episode_steps=40",
              "--set", "policy_kwargs.net_arch=[16,16]", "--n-envs", "2", "--eval-freq", "0", "--no-progress-bar"]
    assert main(["--algo", algo, "--timesteps", "96", "--seed", "1", "--out", str(out), *common]) == 0
    assert os.path.isfile(out / "replay_buffer.pkl")
    assert main(["--resume", str(out), "--timesteps", "160", "--no-progress-bar"]) == 0
    assert json.loads((out / "run_state.json").read_text())["num_timesteps"] == 160


def test_yaml_files_build_every_algorithm():
    for algo in hparams.ALGOS:
        hp = hparams.load_hyperparams(algo)
        kw = hparams.build_algo_kwargs(algo, hp, n_actions=4)
        assert kw["policy"] == "MlpPolicy" and "env_kwargs" not in kw
    assert hparams.apply_overrides("ppo", {"a": 1}, ["policy_kwargs.net_arch=[8, 8]"])["policy_kwargs"] == {
        "net_arch": [8, 8]}


@pytest.mark.parametrize(("argv", "needle"), [
    (["--algo", "a2c"], "--algo"),
    (["--control", "both"], "--control"),
    (["--sea-state", "12"], "--sea-state"),
    (["--timesteps", "0"], "--timesteps"),
    (["--n-envs", "0"], "--n-envs"),
    (["--n-envs", "1001"], "--n-envs"),
    (["--seed", "-1"], "--seed"),
    (["--eval-freq", "-5"], "--eval-freq"),
    (["--n-eval-episodes", "0"], "--n-eval-episodes"),
    (["--checkpoint-freq", "0"], "--checkpoint-freq"),
    (["--randomize-sea-states", "2", "4"], "--randomize-sea-states"),
    (["--randomize-sea-states", "9"], "--randomize-sea-states"),
    (["--set", "no_such_param=1"], "no_such_param"),
    (["--set", "learning_rate"], "--set"),
    (["--set", "env_kwargs.control=direct"], "--control"),
    (["--set", "env_kwargs.residual_scale=7"], "residual_scale"),
    (["--set", "env_kwargs.bogus=1"], "bogus"),
    (["--set", "policy_kwargs.activation_fn=sigmoid"], "activation_fn"),
    (["--hyperparams", "/no/such.yml"], "--hyperparams"),
    (["--framework", "jax"], "--framework"),
    (["--framework", "rllib", "--algo", "sac"], "--algo"),
])
def test_bad_arguments_name_the_parameter(tmp_path, capsys, argv, needle):
    steps = [] if "--timesteps" in argv else ["--timesteps", "64"]
    with pytest.raises(SystemExit) as exc:
        main([*argv, *steps, "--out", str(tmp_path / "run"), "--no-progress-bar"])
    assert exc.value.code == 2
    assert needle in capsys.readouterr().err
    assert not (tmp_path / "run").exists()


def test_out_and_resume_errors(tmp_path, capsys, run_a):
    (tmp_path / "full").mkdir()
    (tmp_path / "full" / "x").write_text("x")
    cases = [(["--out", str(tmp_path / "full")], "--resume"),
             (["--resume", str(tmp_path / "nothing")], "--resume"),
             (["--resume", str(run_a), "--algo", "sac"], "--algo"),
             (["--resume", str(run_a), "--out", str(tmp_path / "o")], "--out"),
             ([], "--out")]
    for argv, needle in cases:
        with pytest.raises(SystemExit) as exc:
            main([*argv, "--no-progress-bar"])
        assert exc.value.code == 2, argv
        assert needle in capsys.readouterr().err, argv


@pytest.mark.parametrize(("setting", "needle"), [("learning_rate=fast", "learning rate"),
                                                 ("n_steps=-4", "hyperparameters")])
def test_bad_hyperparameter_values_fail_before_the_run(tmp_path, capsys, setting, needle):
    with pytest.raises(SystemExit):
        main(["--set", setting, "--timesteps", "64", "--out", str(tmp_path / "run"), "--no-progress-bar"])
    assert needle in capsys.readouterr().err
    assert not (tmp_path / "run").exists()


def test_sigterm_stops_with_a_checkpoint_and_resume_finishes(tmp_path):
    import signal
    import subprocess
    import sys
    import time

    out = tmp_path / "run"
    cmd = [sys.executable, "-m", "agents.train", "--timesteps", "1000000", "--seed", "2", "--out", str(out), *TINY]
    env = {**os.environ, "PYTHONPATH": os.getcwd() + os.pathsep + os.environ.get("PYTHONPATH", "")}
    proc = subprocess.Popen(cmd, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.time() + 60
    while not (out / "checkpoint.zip").exists() and time.time() < deadline:
        time.sleep(0.2)
    proc.send_signal(signal.SIGTERM)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 143, err  # 128 + SIGTERM
    state = json.loads((out / "run_state.json").read_text())
    done = state["num_timesteps"]
    assert 128 <= done < 1_000_000 and state["segments"][0]["interrupted"]
    assert PPO.load(out / "checkpoint.zip", device="cpu").num_timesteps == done
    assert main(["--resume", str(out), "--timesteps", str(done + 128), "--no-progress-bar"]) == 0
    assert json.loads((out / "run_state.json").read_text())["num_timesteps"] == done + 128


def test_atomic_write_replaces_whole_file_with_normal_permissions(tmp_path):
    from agents.atomic import write_bytes_atomic

    path = tmp_path / "f.bin"
    write_bytes_atomic(str(path), b"old")
    write_bytes_atomic(str(path), b"new contents")
    assert path.read_bytes() == b"new contents"
    assert os.stat(path).st_mode & 0o044 == 0o044
    assert os.listdir(tmp_path) == ["f.bin"]
