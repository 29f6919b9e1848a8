"""The self-contained HTML report of one record, or of every method on one record."""
