"""Fixtures of the io tests: MAT v7.3 files written as MATLAB does (HDF5 behind a 512-byte MATLAB
header, matrices stored column-major), with h5py alone: the tests' stand-in for MATLAB's
``save -v7.3``."""

import h5py
import numpy as np
import pytest

_CLASSES = {"f8": "double", "f4": "single", "i1": "int8", "i2": "int16", "i4": "int32",
            "i8": "int64", "u1": "uint8", "u2": "uint16", "u4": "uint32", "u8": "uint64"}


def _save_mat73(path, variables: dict) -> None:
    """Each variable as MATLAB v7.3 stores it: at least 2-D (a vector is n x 1), transposed."""
    with h5py.File(path, "w", userblock_size=512) as f:
        for name, value in variables.items():
            a = np.asarray(value)
            a = a.reshape(-1, 1) if a.ndim == 1 else a.reshape(1, 1) if a.ndim == 0 else a
            d = f.create_dataset(name, data=a.T)  # MATLAB's column-major order
            d.attrs["MATLAB_class"] = np.bytes_(_CLASSES[a.dtype.str[1:]])
    header = b"MATLAB 7.3 MAT-file, Platform: GLNXA64, Created on: Wed Dec 16 2026 HDF5 schema 1.00 ."
    with open(path, "r+b") as fh:
        fh.write(header.ljust(116, b" ") + b"\x00" * 8 + b"\x00\x02IM")


@pytest.fixture
def save_mat73():
    """``save_mat73(path, {"name": array, ...})``: a MAT v7.3 file as MATLAB writes it."""
    return _save_mat73
