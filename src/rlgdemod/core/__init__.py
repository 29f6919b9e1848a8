"""The compiled C core (csrc/) as Python sees it: the ctypes binding and the counter unwrapper.

The lowest layer: it imports nothing of rlgdemod but :mod:`rlgdemod.errors`.
"""
