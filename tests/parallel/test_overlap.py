"""rlgdemod.parallel.overlap: the default segments evened out over the workers."""

import pytest

from rlgdemod.parallel.overlap import SEGMENT_OVERLAPS, Plan, balance_segments


def _plan(segment, overlap, block=32, rule="measured"):
    return Plan(rule, overlap, 256, segment, block, {})


@pytest.mark.parametrize("n, segment, overlap, workers", [
    (14_400_000, 1 << 20, 54_624, 2),       # the bench's 1 h record, settings given: 14 stay 14
    (14_400_000, 1_863_168, 155_264, 2),    # configured: 8 segments, the last one short before
    (13_000_000, 1 << 20, 20_480, 2),       # 13 segments: 14 of them on 2 workers
    (345_600_000, 1 << 20, 21_216, 64),     # a 24 h axis on 64 workers: 330 -> 384
])
def test_segments_are_even_and_a_multiple_of_the_workers(n, segment, overlap, workers):
    p = balance_segments(_plan(segment, overlap), n, workers)
    count = -(-n // p.segment)
    assert count % workers == 0
    assert p.segment % 32 == 0 and p.segment * count >= n
    assert n - (count - 1) * p.segment > p.segment - 32 * count  # the last is as long, to the grid
    assert p.segment >= SEGMENT_OVERLAPS * overlap * (1 - 1e-9) or count == -(-n // segment)


def test_segments_are_not_cut_below_twelve_overlaps():
    """One segment more than a multiple of the workers, and segments at their floor of 12
    overlaps: rounding up would shorten them below it, so the count stays."""
    overlap = 10_000
    seg = SEGMENT_OVERLAPS * overlap
    n = 3 * seg - 5
    p = balance_segments(_plan(seg, overlap, block=1), n, 2)
    assert -(-n // p.segment) == 3


def test_a_serial_plan_is_left_alone():
    p = balance_segments(_plan(1 << 20, 0, rule="serial"), 5_000_000, 2)
    assert p.segment == 1 << 20


@pytest.mark.parametrize("n, floor, workers, count", [
    (14_400_000, 1_668_096, 2, 2),      # the bench's 1 h record configured: 2 of 7.2 M, not 9
    (14_400_000, 1 << 20, 2, 2),        # settings given: 2, not 14
    (345_600_000, 1 << 20, 64, 64),     # a 24 h axis on 64 workers: one segment each
    (3_000_000, 1 << 20, 4, 2),         # too short for 4 segments of the floor: 2
    (900_000, 1 << 20, 2, 1),           # shorter than one: the whole record, one task
])
def test_tasks_that_write_their_outputs_get_one_long_segment_a_worker(n, floor, workers, count):
    from rlgdemod.parallel.overlap import spread_segments

    p = spread_segments(_plan(floor, 50_000), n, workers)
    assert -(-n // p.segment) == count
    assert p.segment % 32 == 0 and p.segment * count >= n > p.segment * (count - 1)
    assert p.segment >= floor or count == 1


def test_a_serial_plan_is_not_spread():
    from rlgdemod.parallel.overlap import spread_segments

    assert spread_segments(_plan(1 << 20, 0, rule="serial"), 5_000_000, 2).segment == 1 << 20
