"""soilpen.study(): the Hertz dt study as a DataFrame (second order against the
analytic contact time), the plot, bad input refused, a Dask client, pandas missing."""
import math
import os
import sys
from pathlib import Path

import pytest

import soilpen

pd = pytest.importorskip("pandas")

ROOT = Path(__file__).resolve().parents[1]
HERTZ = ROOT / "cases" / "studies" / "hertz_dt.toml"
DTS = [8e-7, 4e-7, 2e-7]


def test_hertz_dt_study_is_second_order(tmp_path):
    df = soilpen.study(HERTZ, vary={"simulation.dt": DTS}, reference="hertz", out=tmp_path / "s", jobs=2)
    assert list(df.columns[:5]) == ["simulation.dt", "error", "wall_time_s", "particles", "particle_steps_per_s"]
    assert list(df["simulation.dt"]) == DTS
    assert (df["status"] == "completed").all()
    assert (df["particles"] == 2).all()
    # Halving dt divides a second-order error by 4: order 1.8–2.2 (measured 1.99–2.02).
    e = df["error"].to_numpy()
    orders = [math.log2(e[i] / e[i + 1]) for i in range(len(e) - 1)]
    assert all(1.8 < p < 2.2 for p in orders), (e, orders)
    report = df.attrs["study"]
    assert report["estimate"] is False and "Hertz" in report["reference"]
    assert (tmp_path / "s" / "study.csv").is_file() and (tmp_path / "s" / "study.json").is_file()
    again = soilpen.read_study(tmp_path / "s")
    assert list(again["error"]) == list(df["error"])
    png = soilpen.study_plot(df, str(tmp_path / "study.png"))
    with open(png, "rb") as f:
        assert f.read(8) == b"\x89PNG\r\n\x1a\n"
    assert os.path.getsize(png) > 5000


def test_bad_input_is_refused(tmp_path):
    with pytest.raises(ValueError, match="close valid keys: simulation.dt_safety"):
        soilpen.study(HERTZ, vary={"simulation.dt_safty": [0.1]}, out=tmp_path / "a")
    with pytest.raises(ValueError, match="no values"):
        soilpen.study(HERTZ, vary={"simulation.dt": []}, out=tmp_path / "a")
    with pytest.raises(ValueError, match="list of numbers"):
        soilpen.study(HERTZ, vary={"simulation.dt": "1e-7"}, out=tmp_path / "a")
    with pytest.raises(ValueError, match="neither scene, hertz, bar, finest"):
        soilpen.study(HERTZ, vary={"simulation.dt": [1e-7]}, reference="missing.toml", out=tmp_path / "a")
    assert not (tmp_path / "a").exists()
    mine = tmp_path / "mine"
    mine.mkdir()
    (mine / "data.csv").write_text("precious")
    with pytest.raises(OSError, match="did not write"):
        soilpen.study(HERTZ, vary={"simulation.dt": [4e-7]}, reference="hertz", out=mine)
    assert (mine / "data.csv").read_text() == "precious"
    assert not (mine / "variants").exists()


def test_dask_client_gives_the_same_results(tmp_path):
    distributed = pytest.importorskip("distributed")
    local = soilpen.study(HERTZ, vary={"simulation.dt": DTS}, reference="hertz", out=tmp_path / "l", jobs=1)
    with distributed.Client(processes=False, n_workers=1, threads_per_worker=2,
                            dashboard_address=None) as client:
        df = soilpen.study(HERTZ, vary={"simulation.dt": DTS}, reference="hertz", client=client,
                           out=tmp_path / "d")
    # Deterministic engine: the measures agree bit for bit whatever runs them.
    assert list(df["contact_time_s"]) == list(local["contact_time_s"])


def test_missing_pandas_is_a_clear_import_error(monkeypatch):
    monkeypatch.setitem(sys.modules, "pandas", None)
    with pytest.raises(ImportError, match="needs pandas"):
        soilpen.study(HERTZ, vary={"simulation.dt": [4e-7]}, reference="hertz")
