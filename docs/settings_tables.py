"""Rewrite the settings tables of README.md and docs/methods.md from rlgdemod.settings.

    python docs/settings_tables.py        (from anywhere; needs the package importable)

tests/test_settings.py fails while a table differs from what this writes.
"""

from pathlib import Path

from rlgdemod.settings import write_doc_tables

if __name__ == "__main__":
    for path in write_doc_tables(Path(__file__).resolve().parents[1]):
        print(f"{path}: settings table written")
