"""One 3-axis recording in every input format gives the same zero-lag output (issue 12): CSV with
commas, CSV with semicolons and decimal commas (both by pandas, with a time column that gives the
rate), .npy and .npz (numpy), raw interleaved int32 and big-endian uint32 dumps (--axes 3), MAT v5
(scipy.io), MAT v7.3 and HDF5 (h5py).

The record is 200 000 samples (50 s at 4 kHz); ``RLGDEMOD_FORMATS_SAMPLES=1000000 pytest
tests/io/test_input_formats.py`` runs the issue's 1 M-sample case.
"""

import os

import h5py
import numpy as np
import pandas as pd
import pytest
import scipy.io

from rlgdemod.cli.main import main
from rlgdemod.io import load_result
from rlgdemod.sim.simulator import simulate

pytestmark = pytest.mark.slow

SAMPLES = int(os.environ.get("RLGDEMOD_FORMATS_SAMPLES", 200_000))
FS = 4000.0
NAMES = ["counts_x", "counts_y", "counts_z"]


def _write_all(tmp_path, counts, save_mat73) -> dict:
    """name -> (path, extra demod flags)."""
    t = np.arange(len(counts)) / FS
    frame = pd.DataFrame({"time_s": t, **{n: counts[:, j] for j, n in enumerate(NAMES)}})
    frame.to_csv(tmp_path / "comma.csv", index=False)
    frame.to_csv(tmp_path / "semicolon.csv", sep=";", decimal=",", index=False)
    np.save(tmp_path / "rec.npy", counts)
    np.savez(tmp_path / "rec.npz", counts=counts, fs=FS)
    counts.astype("<i4").tofile(tmp_path / "rec.i32")          # interleaved: x y z x y z ...
    counts.astype(">u4").tofile(tmp_path / "rec_be.u32")
    scipy.io.savemat(tmp_path / "v5.mat", {"gyro": counts.astype(np.int32), "fs": FS})
    save_mat73(tmp_path / "v73.mat", {"gyro": counts.astype(np.float64), "fs": FS})
    with h5py.File(tmp_path / "rec.h5", "w") as f:
        f.create_dataset("imu/counts", data=counts.astype(np.int32)).attrs["fs"] = FS
    raw = ["--fs", "4000", "--axes", "3"]
    return {"csv ,": ("comma.csv", []), "csv ; decimal comma": ("semicolon.csv", []),
            "npy": ("rec.npy", ["--fs", "4000"]), "npz": ("rec.npz", []),
            "raw int32 --axes 3": ("rec.i32", raw),
            "raw uint32 big-endian": ("rec_be.u32", raw + ["--byte-order", "big"]),
            "mat v5": ("v5.mat", []), "mat v7.3": ("v73.mat", []), "h5": ("rec.h5", [])}


def test_every_input_format_gives_the_same_zero_lag(tmp_path, capsys, save_mat73):
    rec = simulate("three_axes", seconds=SAMPLES / FS, seed=7)
    # positive readings that fit 32 bits: one set of numbers, whatever the word's sign
    counts = rec.counts.astype(np.int64) + 1_000_000
    assert counts.shape == (SAMPLES, 3) and counts.min() > 0
    outputs = {}
    for name, (file, flags) in _write_all(tmp_path, counts, save_mat73).items():
        out = tmp_path / f"{file}.out.npz"
        code = main(["demod", str(tmp_path / file), "-o", str(out), "-q", *flags])
        err = capsys.readouterr().err
        assert code == 0 and err == "", (name, err)
        got = load_result(out)
        assert got.fs == FS and got.zero_lag.shape == (SAMPLES, 3), name
        outputs[name] = got.zero_lag
    reference = outputs["npy"]
    worst = {name: float(np.abs(z - reference).max()) for name, z in outputs.items()}
    print("largest |zero_lag - the .npy's| per format, pulses:", worst)  # shown with -s
    assert all(w <= 1e-9 for w in worst.values()), worst
