"""rlgdemod: zero-latency demodulation of mechanically dithered ring laser gyroscopes."""

__version__ = "0.1.0"
