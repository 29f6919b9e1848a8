"""Filter design and configuration from the data: the FIR low-pass, the band-pass dither reference,
the dither frequency and period found in a record.

>>> from rlgdemod.design.filters import design_filters
>>> design_filters(4000.0).delay_samples
40
"""

from rlgdemod.design.filters import (DEFAULT_FILTER_SETTINGS, FilterDesign, design_bandpass,
                                     design_filters, design_lowpass)

__all__ = ["DEFAULT_FILTER_SETTINGS", "FilterDesign", "design_bandpass", "design_filters",
           "design_lowpass"]
