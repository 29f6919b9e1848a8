"""The demodulation methods: the registry that binds each to the C core, kalman-iq's design and
tuning, and the plain NumPy references that the tests hold the C core against.
"""
