import pytest

from baselines.evaluate import evaluate


def test_shaped_noise_turn_is_refused():
    with pytest.raises(ValueError, match="shaped_noise"):
        evaluate(sea="shaped_noise", duration=20.0, turn_rate=0.05)


@pytest.mark.parametrize("turn_start", [30.0, float("nan")])
def test_turn_start_outside_the_run_names_it(turn_start):
    with pytest.raises(ValueError, match="turn_start"):
        evaluate(sea="calm", duration=20.0, warmup=0.0, turn_rate=0.05, turn_start=turn_start)


def test_control_period_must_be_whole_physics_steps():
    with pytest.raises(ValueError, match="control_dt"):
        evaluate(sea="calm", duration=10.0, dt=0.03, control_dt=0.05)


def test_sb3_control_reaches_the_evaluator():
    from baselines.cli_eval import _grid, build_parser

    for mode in ("direct", "residual"):
        args = build_parser().parse_args(["--controller", "some/model.zip", "--sb3-control", mode])
        assert {kw["sb3_control"] for kw in _grid(args)} == {mode}


@pytest.mark.parametrize("ramp", [-1.0, 601.0, float("nan")])
def test_sea_ramp_out_of_range_names_it(ramp, capsys):
    from baselines.cli_eval import main

    with pytest.raises(ValueError, match="sea_ramp_s"):
        evaluate(sea="calm", duration=10.0, sea_ramp_s=ramp)
    with pytest.raises(SystemExit) as exc:
        main(["--sea", "calm", "--duration-s", "10", "--sea-ramp-s", str(ramp), "--no-progress"])
    assert exc.value.code == 2
    assert "--sea-ramp-s" in capsys.readouterr().err
