"""Reading counter recordings (.npy, .npz, .csv, raw dumps) and writing results (.npz, .csv)."""

from rlgdemod.io.files import ResultWriter, load_result, open_counts

__all__ = ["ResultWriter", "load_result", "open_counts"]
