"""Figures: the seed paper's Fig. 2-6 and more, their data (NumPy) and their drawing (matplotlib)."""
