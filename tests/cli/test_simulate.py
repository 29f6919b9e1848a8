"""``rlgdemod simulate`` (rlgdemod.cli.simulate): every output format, several gyros, errors as
one line."""

import argparse
import json

import numpy as np
import pytest

from rlgdemod.cli import simulate as cli_simulate
from rlgdemod.cli.main import main
from rlgdemod.errors import InputError
from rlgdemod.sim import simulator as sim


def cli(argv):
    parser = argparse.ArgumentParser(prog="rlgdemod simulate")
    cli_simulate.add_arguments(parser)
    return cli_simulate.run(parser.parse_args(argv))


def test_cli_writes_npz_npy_csv_and_raw(tmp_path, capsys):
    args = ["radar_scan", "--seconds", "0.5", "--seed", "3", "--set", "noise_injection=0.43",
            "--dither-hz", "350", "--counter-bits", "16"]
    rec = sim.simulate("radar_scan", seconds=0.5, seed=3, noise_injection=0.43, dither_hz=350,
                       counter_bits=16)
    assert cli(args + ["-o", str(tmp_path / "r.npz")]) == 0
    assert "r.npz" in capsys.readouterr().out
    with np.load(tmp_path / "r.npz") as z:
        assert np.array_equal(z["counts"], rec.counts) and np.array_equal(z["truth"], rec.truth)
        assert float(z["fs"]) == 4000.0 and int(z["counter_bits"]) == 16
        assert json.loads(str(z["params_json"]))["noise_injection"] == 0.43
    assert cli(args + ["-o", str(tmp_path / "r.npy")]) == 0
    assert np.array_equal(np.load(tmp_path / "r.npy"), rec.counts)
    assert np.load(tmp_path / "r.npy").dtype == np.int16  # a 16-bit counter, unwrapped by demod
    assert np.array_equal(np.load(tmp_path / "r.truth.npy"), rec.truth)
    assert cli(args + ["-o", str(tmp_path / "r.csv")]) == 0
    lines = (tmp_path / "r.csv").read_text().splitlines()
    assert lines[:2] == ["# fs=4000 counter_bits=16", "counts"]
    assert [int(x) for x in lines[2:]] == rec.counts.tolist()
    truth = np.loadtxt(tmp_path / "r.truth.csv", delimiter=",", skiprows=1)
    assert np.allclose(truth, rec.truth, atol=1e-6)
    for ext, dtype, width in ((".i16", "<i2", 16), (".i32", "<i4", 32), (".i64", "<i8", 64),
                              (".bin", "<i2", 16)):
        assert cli(args + ["-o", str(tmp_path / f"r{ext}")]) == 0
        raw = np.fromfile(tmp_path / f"r{ext}", dtype=dtype)
        # the dump wraps at its own width, so unwrapping modulo that width gives the counts back
        assert np.array_equal(sim.unwrap_counts(raw, width), rec.unwrapped())
        if width == 16:
            assert np.array_equal(raw, rec.counts)
        assert (tmp_path / "r.truth.npy").exists()


def test_cli_npz_of_a_lock_in_record_carries_its_lock_in_error(tmp_path):
    assert cli(["lock_in", "--seconds", "0.5", "--seed", "4", "-o", str(tmp_path / "l.npz")]) == 0
    rec = sim.simulate("lock_in", seconds=0.5, seed=4)
    with np.load(tmp_path / "l.npz") as z:
        assert np.array_equal(z["lock_error"], rec.lock_error)
        assert np.array_equal(z["sensed"], rec.sensed()) and not np.array_equal(z["sensed"], z["truth"])
    assert cli(["static", "--seconds", "0.5", "-o", str(tmp_path / "s.npz")]) == 0
    with np.load(tmp_path / "s.npz") as z:
        assert "lock_error" not in z.files and "sensed" not in z.files


def test_cli_three_axes_csv_and_narrow_raw(tmp_path):
    assert cli(["three_axes", "--seconds", "0.1", "-o", str(tmp_path / "t.csv")]) == 0
    assert (tmp_path / "t.csv").read_text().splitlines()[1] == "counts_x,counts_y,counts_z"
    assert (tmp_path / "t.truth.csv").read_text().splitlines()[0] == "truth_x,truth_y,truth_z"
    assert cli(["high_rate", "--seconds", "0.1", "-o", str(tmp_path / "h.i16")]) == 0
    rec = sim.simulate("high_rate", seconds=0.1)
    raw = np.fromfile(tmp_path / "h.i16", dtype="<i2")
    assert np.array_equal(raw, ((rec.counts + 2**15) % 2**16) - 2**15)


def test_cli_list_and_errors(tmp_path, capsys):
    assert cli(["--list"]) == 0
    out = capsys.readouterr().out
    assert all(name in out for name in sim.list_scenarios())
    for argv, word in [([], "SCENARIO"), (["nope"], "nope"), (["static", "--set", "x"], "NAME=VALUE"),
                       (["static", "--set", "bogus=1"], "bogus"),
                       (["static", "-o", str(tmp_path / "a.txt")], ".txt"),
                       (["static", "--fs", "500"], "Nyquist"),
                       (["static", "--dither-hz", "3", "--set", "dither_hz=4"], "dither_hz"),
                       (["static", "-o", str(tmp_path / "no" / "a.npz")], "does not exist")]:
        with pytest.raises(InputError, match=word):
            cli(argv)
    assert cli_simulate.parse_value("[1, 2]") == [1, 2]
    assert cli_simulate.parse_value("2e3") == 2000.0
    assert cli_simulate.parse_value("adler") == "adler"


def test_cli_simulate_absurd_seconds_is_one_line(tmp_path, capsys):
    assert main(["simulate", "static", "--seconds", "1e300", "-o", str(tmp_path / "x.npz")]) == 2
    err = capsys.readouterr().err.strip()
    assert "\n" not in err and "more than the simulator's" in err, err


def test_cli_simulate_refuses_a_raw_dump_of_several_gyros(tmp_path, capsys):
    # tofile() would interleave the three axes into one record three times as long
    out = tmp_path / "t3.i16"
    assert main(["simulate", "three_axes", "--seconds", "1", "-o", str(out)]) == 2
    err = capsys.readouterr().err.strip()
    assert "holds one gyro" in err and "has 3" in err and "\n" not in err, err
    assert not out.exists()
