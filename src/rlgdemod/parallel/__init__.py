"""Parallel demodulation on Dask: one long record in overlapping segments (:mod:`.segments`).

Dask (``pip install "rlgdemod[dask]"``) is imported only when a function here runs, so that the
rest of the package works without it. The public entry point is :func:`rlgdemod.dask.demodulate`.
"""
