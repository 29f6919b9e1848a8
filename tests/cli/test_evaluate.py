"""``rlgdemod evaluate`` (rlgdemod.cli.evaluate): outputs in each format, truths and counts from
every file kind, errors as one line naming the file."""

from __future__ import annotations

import argparse
import json

import numpy as np
import pytest

from rlgdemod.cli import evaluate as cli_evaluate
from rlgdemod.cli.main import main
from rlgdemod.errors import InputError
from rlgdemod.metrics import evaluate
from conftest import D, FS, delayed, demod_result, dither_case, dithered_record


# --------------------------------------------------------------------------------------------------
# the command line


def parse(argv):
    parser = argparse.ArgumentParser(prog="rlgdemod evaluate")
    cli_evaluate.add_arguments(parser)
    return parser.parse_args([str(a) for a in argv])


@pytest.fixture(scope="module")
def record():
    _, truth, counts, zl = dither_case(seconds=2.0)
    fir = delayed(truth, D)
    return truth, counts, zl, fir


def test_cli_npz_round_trip(tmp_path, record, capsys):
    truth, counts, zl, fir = record
    out = tmp_path / "out.npz"
    settings = json.dumps([{"dither_hz": 343.0}])
    np.savez(out, zero_lag=zl, fir=fir, stripped=zl, gains=np.zeros((zl.size, 2)), fs=FS, delay=D,
             counts=counts, method="kalman", settings=settings)
    np.save(tmp_path / "truth.npy", truth)
    assert cli_evaluate.run(parse([out, "--truth", tmp_path / "truth.npy", "--json"])) == 0
    got = json.loads(capsys.readouterr().out)
    want = evaluate(demod_result(zl, fir=fir, settings=[{"dither_hz": 343.0}]), truth, counts=counts)
    assert got == json.loads(json.dumps(want))
    assert got["axes"][0]["dither"]["dither_hz_source"] == "settings"
    # the table, truth from an .npz
    np.savez(tmp_path / "truth.npz", truth=truth)
    assert cli_evaluate.run(parse([out, "--truth", tmp_path / "truth.npz"])) == 0
    text = capsys.readouterr().out
    assert "zero_lag_err_rms" in text and "pulses" in text and "dB" in text


def test_cli_csv_several_axes(tmp_path, record, capsys):
    truth, counts, zl, fir = record
    out = tmp_path / "out.csv"
    cols = {}
    for j, scale in enumerate((1.0, -2.0)):
        cols.update({f"zero_lag_{j}": scale * zl, f"fir_{j}": scale * fir,
                     f"stripped_{j}": scale * zl, f"w1_{j}": np.zeros(zl.size),
                     f"w2_{j}": np.ones(zl.size)})
    np.savetxt(out, np.column_stack(list(cols.values())), delimiter=",", header=",".join(cols),
               comments="")
    tcsv = tmp_path / "truth.csv"
    np.savetxt(tcsv, np.column_stack([truth, -2.0 * truth]), delimiter=",",
               header="truth_x,truth_y", comments="")  # as `rlgdemod simulate` names them
    assert cli_evaluate.run(parse([out, "--truth", tcsv, "--fs", FS, "--delay", D, "--json"])) == 0
    got = json.loads(capsys.readouterr().out)
    assert got["n_axes"] == 2
    r0 = got["axes"][0]["vs_truth"]["zero_lag_err_rms_pulses"]
    r1 = got["axes"][1]["vs_truth"]["zero_lag_err_rms_pulses"]
    assert r1 == pytest.approx(2.0 * r0, rel=1e-6)
    assert got["axes"][1]["vs_truth"]["fir_lag_samples"] == pytest.approx(D, abs=1e-3)
    # fs and delay from comment lines; one axis without suffixes; truth as the first column
    one = tmp_path / "one.csv"
    with open(one, "w") as fh:
        fh.write(f"# fs={FS:g} delay={D}\nzero_lag,fir,stripped,w1,w2\n")
        np.savetxt(fh, np.column_stack([zl, fir, zl, zl * 0, zl * 0]), delimiter=",")
    np.savetxt(tmp_path / "t1.csv", truth, header="angle_pulses", comments="")
    assert cli_evaluate.run(parse([one, "--truth", tmp_path / "t1.csv"])) == 0
    text = capsys.readouterr().out  # a table, not JSON
    assert text.startswith("rlgdemod evaluate: method unknown, 1 axis")
    assert "against the truth" in text
    assert "FIR delay 40 samples = 10 ms" in text


def test_cli_counts_from_a_wrapping_counter(tmp_path, record, capsys):
    # `rlgdemod simulate` writes the counter as it shows: wrapped to counter_bits
    truth, counts, zl, fir = record
    out = tmp_path / "out.npz"
    np.savez(out, zero_lag=zl, fir=fir, stripped=zl, fs=FS, delay=D)
    whole = np.round(counts).astype(np.int64) + 32000  # crosses +2**15 on the way
    wrapped = (whole + 2**15) % 2**16 - 2**15
    assert np.any(wrapped != whole)
    runs = []
    for name, c in (("sim.npz", wrapped), ("plain.npz", whole)):
        np.savez(tmp_path / name, counts=c, truth=truth, counter_bits=np.int64(16), fs=FS)
        args = ["--truth", tmp_path / name, "--counts", tmp_path / name, "--json"]
        assert cli_evaluate.run(parse([out, *args])) == 0
        runs.append(json.loads(capsys.readouterr().out)["axes"][0]["dither"])
    assert runs[0] == runs[1]
    assert runs[0]["raw_dither_amplitude_pulses"] == pytest.approx(480.0, rel=0.02)


def test_cli_error_messages(tmp_path, record):
    truth, counts, zl, fir = record
    run = cli_evaluate.run
    with pytest.raises(InputError, match=r"nope\.npz: no such file"):
        run(parse([tmp_path / "nope.npz"]))
    no_fir = tmp_path / "nofir.npz"
    np.savez(no_fir, zero_lag=zl, stripped=zl, fs=FS, delay=D)
    with pytest.raises(InputError, match=r"nofir\.npz: no array 'fir' \(has: "):
        run(parse([no_fir]))
    out = tmp_path / "out.npz"
    np.savez(out, zero_lag=zl, fir=fir, stripped=zl, fs=FS, delay=D)
    np.save(tmp_path / "short.npy", truth[:-5])
    msg = rf"short\.npy has {zl.size - 5} samples but .*out\.npz has {zl.size}"
    with pytest.raises(InputError, match=msg):
        run(parse([out, "--truth", tmp_path / "short.npy"]))
    bad = truth.copy()
    bad[321] = np.nan
    np.save(tmp_path / "bad.npy", bad)
    msg = r"bad\.npy: the array has a non-finite value at sample 321$"
    with pytest.raises(InputError, match=msg):
        run(parse([out, "--truth", tmp_path / "bad.npy"]))
    nan_out = tmp_path / "nanout.npz"
    zl_bad = zl.copy()
    zl_bad[9] = np.inf
    np.savez(nan_out, zero_lag=zl_bad, fir=fir, stripped=zl, fs=FS, delay=D)
    msg = r"nanout\.npz: array 'zero_lag' has a non-finite value at sample 9$"
    with pytest.raises(InputError, match=msg):
        run(parse([nan_out]))
    tiny = tmp_path / "tiny.npz"
    np.savez(tiny, zero_lag=zl[:500], fir=fir[:500], stripped=zl[:500], fs=FS, delay=D)
    msg = r"tiny\.npz: record too short .* 500 samples, need at least 1144"
    with pytest.raises(InputError, match=msg):
        run(parse([tiny]))
    csv = tmp_path / "out.csv"
    np.savetxt(csv, np.column_stack([zl, zl]), delimiter=",", header="zero_lag,stripped",
               comments="")
    msg = r"out\.csv: no column 'fir' \(header: zero_lag,stripped\)"
    with pytest.raises(InputError, match=msg):
        run(parse([csv, "--fs", FS, "--delay", D]))
    np.savetxt(csv, np.column_stack([zl, fir, zl]), delimiter=",", header="zero_lag,fir,stripped",
               comments="")
    with pytest.raises(InputError, match=r"out\.csv: no sample rate in the file; pass --fs"):
        run(parse([csv]))
    with pytest.raises(InputError, match=r"out\.csv: no FIR delay in the file; pass --delay"):
        run(parse([csv, "--fs", FS]))
    with pytest.raises(InputError, match=r"out\.npz says fs = 4000 Hz but --fs 2000"):
        run(parse([out, "--fs", 2000]))
    np.savez(tmp_path / "t.npz", angle=truth)
    with pytest.raises(InputError, match=r"t\.npz: no array 'truth'"):
        run(parse([out, "--truth", tmp_path / "t.npz"]))
    (tmp_path / "out.txt").write_text("1\n")
    with pytest.raises(InputError, match=r"unsupported file type '\.txt'"):
        run(parse([tmp_path / "out.txt"]))


@pytest.mark.parametrize("ext", [".npz", ".csv"])
def test_cli_evaluates_an_output_without_gains(tmp_path, capsys, ext):
    # fir and integer-period report no gains: demod writes NaN there, which evaluate never reads
    counts, truth = dithered_record(seconds=1.5, rate=2.0, seed=4)
    np.save(tmp_path / "c.npy", counts)
    np.save(tmp_path / "t.npy", truth)
    out = tmp_path / f"fir{ext}"
    assert main(["demod", str(tmp_path / "c.npy"), "--fs", "4000", "-o", str(out), "-q", "--method", "fir",
                 "--dither-hz", "343", *(["--csv-columns", "all"] if ext == ".csv" else [])]) == 0
    capsys.readouterr()
    assert main(["evaluate", str(out), "--truth", str(tmp_path / "t.npy"), "--json"]) == 0
    got = json.loads(capsys.readouterr().out)
    assert got["method"] == "fir"
    # the FIR alone is 40 samples late: at 2 pulses/sample, 80 pulses behind
    assert got["axes"][0]["vs_truth"]["zero_lag_err_rms_pulses"] == pytest.approx(80.0, rel=0.02)
