"""test_dampspec.py: the Python package gives the numbers the command line gives, bit for bit: every result
dict equals the CLI's --json parsed (float == float, so every double is the same), and the channels equal
the CLI's --csv columns (printed so they read back exactly). Plus errors as dampspec.Error naming the
parameter, and numpy arrays whose extremes are the JSON summary's.

Run by ctest (python_bindings) with PYTHONPATH=build/python and DAMPSPEC_CLI=the dampspec binary.
"""
import csv
import json
import os
import subprocess

import numpy as np
import pytest

import dampspec

CLI = os.environ.get("DAMPSPEC_CLI", "dampspec")


def cli_json(*args):
    return json.loads(subprocess.run([CLI, *args, "--json"], check=True, capture_output=True, text=True).stdout)


def without_arrays(result):
    rest = dict(result)
    rest.pop("channels")
    rest.pop("units")
    return rest


def test_version_is_the_commands():
    out = subprocess.run([CLI, "--version"], check=True, capture_output=True, text=True).stdout.split()
    assert out == ["dampspec", dampspec.version()]


@pytest.mark.parametrize("kw,args", [
    ({}, []),
    ({"model": "quarter1", "ms": 400.0, "cs": 2500.0}, ["--model", "quarter1", "--ms", "400", "--cs", "2500"]),
    ({"model": "half-roll", "rebound": "3000,1200,0.1", "compression": "1500,700,0.1"},
     ["--model", "half-roll", "--rebound", "3000,1200,0.1", "--compression", "1500,700,0.1"]),
])
def test_modes_equal_the_cli(kw, args):
    assert dampspec.modes(**kw) == cli_json("modes", *args)


def test_frf_equals_the_cli():
    assert dampspec.frf() == cli_json("frf")
    py = dampspec.frf(model="half-roll", fmin=0.5, fmax=15, points=50, phase="anti", k=25000)
    assert py == cli_json("frf", "--model", "half-roll", "--fmin", "0.5", "--fmax", "15", "--points", "50",
                          "--phase", "anti", "--k", "25000")


def test_simulate_step_equals_the_cli_and_its_csv(tmp_path):
    py = dampspec.simulate(step=0.05, rebound="3000,1200,0.1", compression="1500,800,0.1", duration=3)
    args = ["simulate", "--step", "0.05", "--rebound", "3000,1200,0.1", "--compression", "1500,800,0.1",
            "--duration", "3"]
    assert without_arrays(py) == cli_json(*args)
    path = tmp_path / "run.csv"
    subprocess.run([CLI, *args, "--csv", str(path)], check=True, capture_output=True)
    with open(path, newline="") as fh:
        rows = list(csv.reader(fh))
    header, data = rows[0], np.array([[float(x) if x else np.nan for x in r] for r in rows[1:]])
    for k, name in enumerate(header):
        channel = name.split(" [")[0]
        assert channel in py["channels"], channel
        np.testing.assert_array_equal(py["channels"][channel], data[:, k], err_msg=channel)
    assert py["input"]["samples"] == len(py["channels"]["body_displacement"])


def test_simulate_sweep_summary_is_the_arrays():
    py = dampspec.simulate(sweep="0.5:10:10", amplitude=0.01, duration=12)
    assert without_arrays(py) == cli_json("simulate", "--sweep", "0.5:10:10", "--amplitude", "0.01",
                                          "--duration", "12")
    x = py["channels"]["body_displacement"]
    assert isinstance(x, np.ndarray) and x.dtype == np.float64
    assert x.max() == py["summary"]["body_displacement"]["max"]
    assert x.min() == py["summary"]["body_displacement"]["min"]


@pytest.mark.parametrize("kw,args", [
    ({"velocity": 0.1}, ["--velocity", "0.1"]),
    ({"amplitude": 0.005, "estimator": "welch", "nfft": 4096, "bands": "0.5:3,3:8",
      "rebound": "3000,1000,0.1", "compression": "1500,600,0.1"},
     ["--amplitude", "0.005", "--estimator", "welch", "--nfft", "4096", "--bands", "0.5:3,3:8",
      "--rebound", "3000,1000,0.1", "--compression", "1500,600,0.1"]),
])
def test_sweep_equals_the_cli(kw, args):
    py = dampspec.sweep("0.5:15:30", **kw)
    assert without_arrays(py) == cli_json("sweep", "--sweep", "0.5:15:30", *args)
    assert py["channels"]["time"][-1] == pytest.approx(py["input"]["duration"])


def test_doe_equals_the_cli():
    py = dampspec.doe(["hs=500:2000", "ls=1500:3500"], step=0.05, duration=3, center=True,
                      response=["body.overshoot_pct", "body.peak_acceleration"],
                      rebound="3000,1200,0.1", compression="1500,800,0.1")
    assert py == cli_json("doe", "--factor", "hs=500:2000", "--factor", "ls=1500:3500", "--step", "0.05",
                          "--duration", "3", "--center", "--response", "body.overshoot_pct",
                          "--response", "body.peak_acceleration", "--rebound", "3000,1200,0.1",
                          "--compression", "1500,800,0.1")
    sweep = dampspec.doe("hs=500:2000", sweep="0.5:15:20", velocity=0.1, rebound="3000,1200,0.1")
    assert sweep == cli_json("doe", "--factor", "hs=500:2000", "--sweep", "0.5:15:20", "--velocity", "0.1",
                             "--rebound", "3000,1200,0.1")


def without_wall_time(result):
    """The design dict without solver.wall_s, the one wall-clock number in it (it differs run to run)."""
    rest = json.loads(json.dumps(result))
    rest["solver"].pop("wall_s")
    return rest


def design_cli_json(*args):
    """`dampspec design ... --json` parsed; exit 3 (targets not all met) still prints the document."""
    r = subprocess.run([CLI, "design", *args, "--json"], capture_output=True, text=True)
    assert r.returncode in (0, 3), r.stderr
    return json.loads(r.stdout)


def test_design_equals_the_cli():
    py = dampspec.design("cs=1000:4000", target="body.overshoot_pct <= 40", minimize="body.peak_acceleration",
                         budget=30, step=0.05, duration=3, rate=200)
    cli = design_cli_json("--step", "0.05", "--duration", "3", "--rate", "200", "--free", "cs=1000:4000",
                          "--target", "body.overshoot_pct <= 40", "--minimize", "body.peak_acceleration",
                          "--budget", "30")
    assert without_wall_time(py) == without_wall_time(cli)
    assert py["objective"]["goal"] == "minimize" and py["free"][0]["name"] == "cs"
    # a knee curve, two free variables, a Pareto pair, seed and spec velocities
    py = dampspec.design(["hs_rebound=500:2000", "ls_compression=800:3000"], target=["body.overshoot_pct <= 45"],
                         pareto=("body.peak_acceleration", "body.settling_time"), points=3, budget=40, seed=3,
                         spec_velocities=[0.1, 0.3, 1], step=0.05, duration=3, rate=200,
                         rebound="3000,1200,0.1", compression="1500,800,0.1")
    cli = design_cli_json("--step", "0.05", "--duration", "3", "--rate", "200", "--rebound", "3000,1200,0.1",
                          "--compression", "1500,800,0.1", "--free", "hs_rebound=500:2000", "--free",
                          "ls_compression=800:3000", "--target", "body.overshoot_pct <= 45", "--pareto",
                          "body.peak_acceleration,body.settling_time", "--points", "3", "--budget", "40",
                          "--seed", "3", "--spec-velocities", "0.1,0.3,1")
    assert without_wall_time(py) == without_wall_time(cli)
    assert len(py["pareto"]) == 3
    with pytest.raises(dampspec.Error) as e:
        dampspec.design("cs=1000:4000", target="body.overshot_pct <= 40", step=0.05)
    assert e.value.param != ""


def test_errors_name_the_parameter():
    with pytest.raises(dampspec.Error) as e:
        dampspec.modes(ms=-5)
    assert e.value.param == "m_s" and "-5" in str(e.value)
    with pytest.raises(dampspec.Error) as e:
        dampspec.sweep("0.5:15:30", velocity=0.1, estimator="welch", nfft=1000)
    assert e.value.param == "nfft"
    with pytest.raises(dampspec.Error):
        dampspec.modes(damper="rebound:oops")
