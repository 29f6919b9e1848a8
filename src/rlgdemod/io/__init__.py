"""Reading counter recordings (.npy, .npz, .csv, raw dumps) and writing results (.npz, .csv).

``checks`` (what every reader checks), ``csvfile`` (the one CSV parser) and ``npz`` (archives) are
the formats; ``readers`` opens recordings of counts and reads a truth, ``pickoff`` a dither pickoff
beside them, ``writers`` writes demodulated output and ``results`` reads it back.
"""

from rlgdemod.io.readers import open_counts
from rlgdemod.io.results import load_result
from rlgdemod.io.writers import ResultWriter

__all__ = ["ResultWriter", "load_result", "open_counts"]
