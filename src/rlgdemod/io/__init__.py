"""Reading counter recordings (.npy, .npz, .csv, .mat, .h5, raw dumps) and writing results
(.npz, .csv).

``checks`` (what every reader checks, and what no gyro does), ``dialect`` (a CSV's separator and
decimal mark), ``csvfile`` (the one CSV parser), ``npz`` (archives), ``matfile`` (.mat and HDF5),
``rawfile`` (raw dumps) and ``samplerate`` (the one rule for the sample rate) are the formats;
``readers`` opens recordings of counts and reads a truth, ``pickoff`` a dither pickoff beside them,
``writers`` writes demodulated output and ``results`` reads it back.
"""

from rlgdemod.io.readers import open_counts
from rlgdemod.io.results import load_result
from rlgdemod.io.writers import ResultWriter

__all__ = ["ResultWriter", "load_result", "open_counts"]
