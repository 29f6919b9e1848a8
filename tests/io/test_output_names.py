"""rlgdemod.io.output_names: the gyros named as the input names them, the columns by quantity,
gyro and unit."""

from rlgdemod.io.output_names import QUANTITIES, csv_columns, gyro_names, parse_csv_quantities


def test_gyro_names_follow_the_input():
    assert gyro_names(["counts_x", "counts_y", "counts_z"], 3) == ["x", "y", "z"]
    assert gyro_names(["counts"], 1) == [""]
    assert gyro_names(["gyro a", "gyro b"], 2) == ["gyro_a", "gyro_b"]
    assert gyro_names(["counts"], 2) == ["0", "1"]  # an array's columns have no names
    assert gyro_names(["counts_x", "counts_x"], 2) == ["0", "1"]  # not distinct
    names = [c.name for c in csv_columns(["x"], QUANTITIES, "lms")]
    assert names == ["time_s", "zero_lag_x_pulses", "fir_x_pulses", "stripped_x_pulses", "w1_x",
                     "w2_x", "counts_x_pulses", "rejected_x"]
    assert [c.name for c in csv_columns([""], ("gains",), "fir")] == []


def test_csv_columns_choice():
    assert parse_csv_quantities("all") == QUANTITIES
    assert parse_csv_quantities(" fir , zero_lag ") == ("zero_lag", "fir")  # in the file's order
