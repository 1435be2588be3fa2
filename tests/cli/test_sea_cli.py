import json

import numpy as np
import pytest

from hydrofoil_env.cli.sea import main


@pytest.mark.parametrize("generator", ["shaped_noise", "spectral"])
def test_sea_cli_writes_json_csv_plot(tmp_path, generator, capsys):
    out = tmp_path / "sea.json"
    csv = tmp_path / "sea.csv"
    png = tmp_path / "sea.png"
    rc = main(["--generator", generator, "--duration-s", "1200", "--dt", "0.05", "--seed", "3",
               "--json", str(out), "--csv", str(csv), "--plot", str(png)])
    assert rc == 0
    data = json.loads(out.read_text())
    for key in ("generator", "spectrum", "hs_m", "wind_speed_kn", "speed_kn", "heading_deg", "m0_target_m2",
                "m0_realised_m2", "variance_error_pct", "psd_max_error_db", "band_hz"):
        assert key in data
    assert data["generator"] == generator
    assert data["hs_m"] == pytest.approx(2.5)
    assert data["wind_speed_kn"] == pytest.approx(20.35, abs=0.01)
    assert abs(data["variance_error_pct"]) < 15.0
    lines = csv.read_text().splitlines()
    assert lines[0] == "t_s,elevation_m,u_mps,w_mps"
    assert len(lines) == 1 + 24000
    assert png.stat().st_size > 10_000
    assert "variance error" in capsys.readouterr().out


def test_sea_cli_regular_reports_encounter_frequency(tmp_path):
    out = tmp_path / "reg.json"
    assert main(["--generator", "regular", "--duration-s", "200", "--dt", "0.01", "--json", str(out)]) == 0
    data = json.loads(out.read_text())
    # 5 ft / 75 ft wave at 40 kn head sea: f_e = 1.16 Hz (physics.md section 0)
    assert data["encounter_frequency_hz"] == pytest.approx(1.16, abs=0.01)
    assert data["realised_peak_hz"] == pytest.approx(data["encounter_frequency_hz"], abs=0.01)
    assert abs(data["variance_error_pct"]) < 1.0


@pytest.mark.parametrize(
    "argv, word",
    [
        (["--dt", "0"], "--dt"),
        (["--dt", "nan"], "--dt"),
        (["--duration-s", "-5"], "--duration-s"),
        (["--hs-m", "-1"], "hs"),
        (["--hs-m", "nan"], "hs"),
        (["--speed-kn", "-3"], "--speed-kn"),
        (["--depth-m", "-1"], "--depth-m"),
        (["--sea-state", "12"], "--sea-state"),
        (["--generator", "nope"], "generator"),
        (["--seed", "-1"], "--seed"),
        (["--wind-speed-kn", "-3"], "--wind-speed-kn"),
    ],
)
def test_sea_cli_bad_input_names_the_parameter(argv, word, capsys):
    with pytest.raises(SystemExit) as exc:
        main(argv + ["--duration-s", "100"] if "--duration-s" not in argv else argv)
    assert exc.value.code == 2
    assert word in capsys.readouterr().err


def test_sea_cli_same_seed_same_series(tmp_path):
    a, b, c = (tmp_path / f"{k}.csv" for k in "abc")
    base = ["--generator", "shaped_noise", "--duration-s", "100", "--dt", "0.05"]
    main(base + ["--seed", "1", "--csv", str(a)])
    main(base + ["--seed", "1", "--csv", str(b)])
    main(base + ["--seed", "2", "--csv", str(c)])
    ta, tb, tc = (np.loadtxt(p, delimiter=",", skiprows=1) for p in (a, b, c))
    assert np.array_equal(ta, tb)
    assert not np.allclose(ta[:, 1], tc[:, 1])


def test_sea_cli_spectral_binnings_and_fine_bands(tmp_path):
    """The encounter bins have no empty 0.03 Hz band in a head sea; the earlier equal-energy bins do."""
    fine = {}
    for binning in ("encounter", "equal_energy"):
        out = tmp_path / f"{binning}.json"
        assert main(["--generator", "spectral", "--spectral-binning", binning, "--duration-s", "1800", "--dt", "0.1",
                     "--seed", "1", "--json", str(out)]) == 0
        data = json.loads(out.read_text())
        assert data["spectral_binning"] == binning and data["n_components"] == 200
        assert data["fine_band_hz"] == 0.03 and len(data["psd_fine_errors_db"]) >= 30
        fine[binning] = data["psd_max_error_db_fine"]
    assert fine["encounter"] <= 1.5 < 10.0 < fine["equal_energy"]


def test_sea_cli_rejects_an_unknown_binning(capsys):
    with pytest.raises(SystemExit) as exc:
        main(["--generator", "spectral", "--spectral-binning", "log"])
    assert exc.value.code == 2
    assert "--spectral-binning" in capsys.readouterr().err
