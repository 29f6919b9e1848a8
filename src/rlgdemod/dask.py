"""Demodulation on Dask: one long record in parallel segments, equal to one serial pass.

``rlgdemod.dask.demodulate(x, fs, ...)`` takes a Dask array of counts chunked in time (a memory-mapped
``.npy`` through :func:`from_npy`, ``dask.array.from_zarr``, an HDF5 dataset) and returns what
:func:`rlgdemod.demodulate` returns, to within 1e-9 pulse; :mod:`rlgdemod.parallel.segments`
explains how (the overlap each method needs, the checks at every cut). Needs the ``dask`` extra
(``pip install "rlgdemod[dask]"``). This module is ``rlgdemod.dask``; the package imports the real
``dask`` with absolute imports, so the two never mix.
"""

from rlgdemod.parallel.overlap import DEFAULT_SEGMENT_SAMPLES, plan_segments
from rlgdemod.parallel.segments import demodulate, from_npy, iter_segments

__all__ = ["DEFAULT_SEGMENT_SAMPLES", "demodulate", "from_npy", "iter_segments", "plan_segments"]
