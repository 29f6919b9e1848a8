"""rlgdemod.io.npz: the extras of a simulated record's archive, and errors naming the field."""

import numpy as np
import pytest

from rlgdemod.errors import InputError
from rlgdemod.io.npz import NpzMetadata, npz_metadata


def test_npz_metadata_reads_what_simulate_writes(tmp_path):
    from rlgdemod.cli.simulate import write_record
    from rlgdemod.sim.simulator import simulate

    rec = simulate("static", 0.2, seed=3, pulse_arcsec=0.5, counter_bits=16)
    p = tmp_path / "sim.npz"
    write_record(rec, p)
    meta = npz_metadata(p, read_truth=True)
    assert (meta.fs, meta.counter_bits, meta.pulse_arcsec) == (rec.fs, 16, 0.5)
    np.testing.assert_array_equal(meta.truth, rec.truth)
    assert npz_metadata(p).truth is None  # the truth only when asked for


def test_npz_metadata_of_a_bare_archive_is_all_none(tmp_path):
    p = tmp_path / "bare.npz"
    np.savez(p, counts=np.arange(5), params_json=np.array("not json"))
    meta = npz_metadata(p, read_truth=True)
    assert meta == NpzMetadata() and meta.truth is None


@pytest.mark.parametrize("fields, match", [
    ({"fs": np.array([4000.0, 8000.0])},
     r"bad\.npz: 'fs' must be one number, got float64 of shape \(2,\)"),
    ({"counter_bits": np.int64(1)},
     r"bad\.npz: counter_bits must be a whole number from 2 to 64, got 1"),
    ({"counter_bits": np.array("sixteen")}, r"bad\.npz: 'counter_bits' must be one number"),
    ({"truth": np.array(["a", "b"])}, r"bad\.npz: array 'truth' is not numeric"),
    ({"fs": np.array([object()], dtype=object)}, r"bad\.npz: 'fs' must be one number"),
])
def test_npz_metadata_names_the_file_and_the_bad_field(tmp_path, fields, match):
    p = tmp_path / "bad.npz"
    np.savez(p, counts=np.arange(5), **fields)
    with pytest.raises(InputError, match=match):
        npz_metadata(p, read_truth=True)


def test_npz_metadata_refuses_what_is_not_an_archive(tmp_path):
    with pytest.raises(InputError, match=r"nope\.npz: no such file"):
        npz_metadata(tmp_path / "nope.npz")
    p = tmp_path / "text.npz"
    p.write_text("counts\n1\n")
    with pytest.raises(InputError, match=r"text\.npz: not a readable \.npz archive"):
        npz_metadata(p)
    q = tmp_path / "array.npz"
    with open(q, "wb") as fh:
        np.save(fh, np.arange(3))
    with pytest.raises(InputError, match=r"array\.npz: not a \.npz archive"):
        npz_metadata(q)
