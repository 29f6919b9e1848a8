"""rlgdemod.dask.demodulate: one long record in parallel segments equals one serial pass."""

import json

import numpy as np
import pytest

pytest.importorskip("distributed", reason="dask[distributed] is not installed (pip install "
                    "'rlgdemod[dask]'): the parallel engine is not tested")

import dask.array as da  # noqa: E402

import rlgdemod  # noqa: E402
import rlgdemod.dask as rdask  # noqa: E402
from rlgdemod.cli import main  # noqa: E402
from rlgdemod.io.results import load_result  # noqa: E402
from rlgdemod.parallel import segments  # noqa: E402
from rlgdemod.sim.simulator import simulate  # noqa: E402

FIELDS = ("zero_lag", "fir", "stripped", "gains")
METHODS = ("kalman-iq", "kalman-paper", "lms", "rls", "notch", "fir", "integer-period")


@pytest.fixture(scope="module")
def cluster():
    """One LocalCluster of two worker processes for the module (it costs seconds to start)."""
    import logging

    from distributed import Client, LocalCluster

    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=":0",
                      silence_logs=logging.ERROR) as c, Client(c) as client:
        yield client


@pytest.fixture(scope="module")
def turntable16():
    """15 s of the paper's turntable (seed 1), read through a 16-bit counter that wraps ~100
    times: unwrapping must be carried exactly across every cut."""
    rec = simulate("turntable", seconds=15.0, seed=1)
    z = np.asarray(rec.counts, dtype=np.int64)
    raw = ((z + 2**15) % 2**16 - 2**15).astype(np.int16)
    return raw, rec.fs


def _assert_serial(par, ser):
    """Equal to 1e-9 pulse, plus the two float64 ulps of the angle that the output's final
    rounding (count + offset) may differ by (1.9e-9 at 1e7 pulses)."""
    for f in FIELDS:
        a, b = np.asarray(getattr(par, f)), np.asarray(getattr(ser, f))
        assert a.shape == b.shape, f
        both_nan = np.isnan(a) & np.isnan(b)
        err = np.where(both_nan, 0.0, np.abs(a - b))
        tol = 1e-9 + 2 * np.spacing(np.abs(b))
        bad = np.flatnonzero((err > tol).ravel())
        assert bad.size == 0, (f"{f}: {bad.size} samples off, worst {np.nanmax(err):.3g} pulses "
                               f"at {bad[0]}")


@pytest.mark.parametrize("segments_n", [4, 64])
@pytest.mark.parametrize("method", METHODS)
def test_segments_equal_demodulate(turntable16, method, segments_n):
    raw, fs = turntable16
    ser = rlgdemod.demodulate(raw, fs=fs, method=method, counter_bits=16)
    seg = -(-raw.shape[0] // segments_n)
    x = da.from_array(raw, chunks=seg // 3 + 1)  # dask's chunks need not be the segments
    par = rdask.demodulate(x, fs=fs, method=method, counter_bits=16, segment_samples=seg,
                           workers=2)
    p = par.settings[0]["parallel"]
    assert p["rule"] in ("exact", "measured"), p  # every method runs in parallel on this record
    assert p["overlap_samples"] > 0 and p["segment_samples"] >= seg
    assert par.settings[0]["parallel_notes"] == []
    _assert_serial(par, ser)
    if "dither_hz_tracked" in ser.settings[0]:  # where the tracker ended, as serially
        assert par.settings[0]["dither_hz_tracked"] == pytest.approx(
            ser.settings[0]["dither_hz_tracked"], abs=1e-9)


def test_kalman_iq_without_tracking_takes_its_overlap_from_the_closed_loop(turntable16):
    raw, fs = turntable16
    kw = dict(fs=fs, counter_bits=16, iq_track_gain=0.0)
    par = rdask.demodulate(da.from_array(raw, chunks=5000), segment_samples=7000, workers=2, **kw)
    p = par.settings[0]["parallel"]
    assert p["rule"] == "analytic"
    rho = p["spectral_radius"][0]
    assert 0 < rho < 1
    # the overlap is where rho^n (times the state's scale) is far below a pulse: at least the
    # spectral radius's own decay to 1e-12 (the norm bound is never shorter)
    assert p["overlap_samples"] >= np.log(1e-12 / p["state_scale_pulses"]) / np.log(rho) - 32
    _assert_serial(par, rlgdemod.demodulate(raw, **kw))


def test_a_state_that_does_not_forget_runs_serially():
    """LMS with no dither in the record: its weights are never excited, so they never forget
    where they started; the run says so and is the serial pass."""
    rng = np.random.default_rng(3)
    counts = np.floor(0.2 * np.arange(40000) + rng.uniform(0, 1, 40000)).astype(np.int64)
    ser = rlgdemod.demodulate(counts, fs=4000.0, method="lms", dither_hz=343.0)
    par = rdask.demodulate(counts, fs=4000.0, method="lms", dither_hz=343.0,
                           segment_samples=4096, workers=2)
    p = par.settings[0]["parallel"]
    assert p["rule"] == "serial" and "run serially" in p["why"], p
    assert any("ran serially" in n for n in par.settings[0]["parallel_notes"])
    _assert_serial(par, ser)


def test_a_record_that_runs_serially_writes_its_outputs_into_out_too(tmp_path):
    """The serial fallback with ``out=``: the client writes each chunk's rows into the files."""
    rng = np.random.default_rng(3)
    counts = np.floor(0.2 * np.arange(40000) + rng.uniform(0, 1, 40000)).astype(np.int64)
    ser = rlgdemod.demodulate(counts, fs=4000.0, method="lms", dither_hz=343.0)
    par = rdask.demodulate(counts, fs=4000.0, method="lms", dither_hz=343.0,
                           segment_samples=4096, workers=2, out=tmp_path / "out")
    assert par.settings[0]["parallel"]["rule"] == "serial"
    assert isinstance(par.zero_lag, np.memmap)
    _assert_serial(par, ser)
    assert np.array_equal(np.load(tmp_path / "out" / "counts.npy"), counts)


def test_a_cut_that_fails_its_check_is_recomputed(turntable16, monkeypatch):
    """An overlap far too short (forced): the checks at the cuts catch it, the cuts are recomputed
    with longer overlaps, and the output is still the serial pass."""
    raw, fs = turntable16
    real = segments.plan_segments

    def short(*a, **k):
        plan = real(*a, **k)
        plan.overlap = 64
        return plan

    monkeypatch.setattr(segments, "plan_segments", short)
    par = rdask.demodulate(raw, fs=fs, counter_bits=16, segment_samples=15000, workers=2)
    notes = par.settings[0]["parallel_notes"]
    assert notes and all("recomputed" in n for n in notes)
    _assert_serial(par, rlgdemod.demodulate(raw, fs=fs, counter_bits=16))


def test_workers_see_their_segment_not_the_record(turntable16, tmp_path, monkeypatch):
    """Memory: every task gets its segment, overlap and check samples, never the record; the
    output goes to memory-mapped .npy files segment by segment."""
    raw, fs = turntable16
    path = tmp_path / "rec.npy"
    np.save(path, raw)
    sizes = []
    real = segments.segment_task

    def spy(spec, block, *a):
        sizes.append(np.asarray(block).shape[0])
        return real(spec, block, *a)

    monkeypatch.setattr(segments, "segment_task", spy)
    x = rdask.from_npy(path, chunk_samples=4000)
    seg = 6000
    par = rdask.demodulate(x, fs=fs, counter_bits=16, segment_samples=seg, workers=2,
                           configure_samples=40000, out=tmp_path / "out")
    p = par.settings[0]["parallel"]
    seg = p["segment_samples"]  # on the tracker's grid of 32 samples: 6016
    assert len(sizes) == -(-raw.shape[0] // seg)
    assert max(sizes) <= seg + p["overlap_samples"] + p["check_samples"] < raw.shape[0]
    assert isinstance(par.zero_lag, np.memmap)
    assert sorted(f.name for f in (tmp_path / "out").iterdir()) == [
        "counts.npy", "fir.npy", "gains.npy", "rejected.npy", "stripped.npy", "zero_lag.npy"]
    # configured from its first 40000 samples, as a stream whose first chunk they are
    demod = rlgdemod.Demodulator(fs=fs, counter_bits=16)
    parts = [demod.process(raw[:40000])] + [demod.process(raw[i:i + 20000])
                                            for i in range(40000, raw.shape[0], 20000)]
    ser = rlgdemod.DemodResult(*(np.concatenate([getattr(q, f) for q in parts]) for f in FIELDS),
                               fs=fs, delay=demod.delay, method=demod.method)
    _assert_serial(par, ser)


@pytest.mark.parametrize("into_files", [True, False])
def test_a_task_reads_and_demodulates_its_window_a_piece_at_a_time(turntable16, tmp_path,
                                                                   monkeypatch, into_files):
    """Memory however long a segment is: a task reads its window PIECE_SAMPLES at a time (by
    offset) and streams the pieces through one demodulator, so that it never holds more; the
    output is still the serial pass, with the 16-bit counter carried across the pieces."""
    from rlgdemod.parallel import blocks, overlap

    raw, fs = turntable16
    path = tmp_path / "rec.npy"
    np.save(path, raw)
    reads = []
    real = blocks.read_npy

    def spy(p, start, stop):
        reads.append((start, stop))
        return real(p, start, stop)

    monkeypatch.setattr(blocks, "read_npy", spy)  # what from_npy's reader (NpyReader) calls
    monkeypatch.setattr(overlap, "PIECE_SAMPLES", 1000)
    x = rdask.from_npy(path, chunk_samples=4000)
    par = rdask.demodulate(x, fs=fs, counter_bits=16, segment_samples=15000, workers=2,
                           configure_samples=40000,
                           out=tmp_path / "out" if into_files else None)
    p = par.settings[0]["parallel"]
    assert p["rule"] == "measured" and p["segment_samples"] > 10 * 1000
    in_tasks = [(a, b) for a, b in reads if (a, b) not in ((0, 40000), (0, 1))]  # the client's
    assert in_tasks and max(b - a for a, b in in_tasks) <= 1000
    demod = rlgdemod.Demodulator(fs=fs, counter_bits=16)
    parts = [demod.process(raw[:40000]), demod.process(raw[40000:])]
    ser = rlgdemod.DemodResult(*(np.concatenate([getattr(q, f) for q in parts]) for f in FIELDS),
                               fs=fs, delay=demod.delay, method=demod.method)
    _assert_serial(par, ser)
    if into_files:  # the unwrapped counts, written piece by piece
        from rlgdemod.core.counter import CounterUnwrapper

        assert np.array_equal(np.load(tmp_path / "out" / "counts.npy"),
                              CounterUnwrapper(16).process(raw))


def test_on_a_cluster_and_from_the_command_line(turntable16, cluster, tmp_path, capsys):
    raw, fs = turntable16
    ser = rlgdemod.demodulate(raw, fs=fs, counter_bits=16)
    par = rdask.demodulate(da.from_array(raw, chunks=9000), fs=fs, counter_bits=16,
                           segment_samples=9000, client=cluster)
    _assert_serial(par, ser)
    # demod --scheduler (--workers N starts its own LocalCluster the same way)
    np.save(tmp_path / "rec.npy", raw)
    addr = cluster.scheduler.address
    assert main(["demod", str(tmp_path / "rec.npy"), "--fs", "4000", "-o", str(tmp_path / "serial.npz"),
                 "-q"]) == 0
    assert main(["demod", str(tmp_path / "rec.npy"), "--fs", "4000", "-o", str(tmp_path / "par.npz"),
                 "--scheduler", addr, "--segment-samples", "12000"]) == 0
    out = capsys.readouterr().out
    assert "parallel: measured overlap" in out
    a, b = np.load(tmp_path / "serial.npz"), np.load(tmp_path / "par.npz")
    assert np.array_equal(a["counts"], b["counts"])
    _assert_serial(load_result(tmp_path / "par.npz"), load_result(tmp_path / "serial.npz"))
    s = json.loads(str(b["settings"]))[0]
    assert s["parallel"]["segment_samples"] == 12000 and s["input_counter_bits"] == 16


def test_demod_workers_writes_its_segments_into_the_npz_writers_scratch(turntable16, tmp_path):
    """demod --workers N into a local .npz: the tasks write straight into the writer's
    memory-mapped scratch arrays (no results travel back), read a piece at a time."""
    raw, fs = turntable16
    np.save(tmp_path / "rec.npy", raw)
    assert main(["demod", str(tmp_path / "rec.npy"), "--fs", "4000", "-o",
                 str(tmp_path / "serial.npz"), "-q"]) == 0
    assert main(["demod", str(tmp_path / "rec.npy"), "--fs", "4000", "-o",
                 str(tmp_path / "par.npz"), "--workers", "2", "--segment-samples", "12000",
                 "-q"]) == 0
    a, b = np.load(tmp_path / "serial.npz"), np.load(tmp_path / "par.npz")
    assert np.array_equal(a["counts"], b["counts"])
    assert np.array_equal(a["rejected"], b["rejected"])
    _assert_serial(load_result(tmp_path / "par.npz"), load_result(tmp_path / "serial.npz"))
    assert json.loads(str(b["settings"]))[0]["parallel"]["rule"] == "measured"


def test_demod_workers_on_a_csv_says_why_and_runs_in_one_process(tmp_path, capsys):
    counts = np.floor(400 * np.sin(2 * np.pi * 343 * np.arange(8000) / 4000)).astype(int)
    (tmp_path / "rec.csv").write_text("counts\n" + "\n".join(map(str, counts)) + "\n")
    assert main(["demod", str(tmp_path / "rec.csv"), "--fs", "4000", "-o", str(tmp_path / "o.npz"),
                 "--workers", "2", "-q"]) == 0
    assert "cannot be read at an offset" in capsys.readouterr().err
    assert (tmp_path / "o.npz").exists()


def test_demod_workers_with_a_time_column_bridges_the_gaps_in_one_process(tmp_path, capsys):
    # a time column is read from a .csv (here), .npz, .mat or HDF5 file: one stream, the same
    # output as without --workers, and a line on stderr that says so (it was a refusal)
    k = np.delete(np.arange(12000), np.arange(6000, 6012))  # 12 samples missing
    counts = np.floor(400 * np.sin(2 * np.pi * 343 * k / 4000) + 0.2 * k).astype(int)
    (tmp_path / "rec.csv").write_text(
        "sample,counts\n" + "".join(f"{a},{c}\n" for a, c in zip(k, counts)))
    common = ["demod", str(tmp_path / "rec.csv"), "--fs", "4000", "--column", "counts",
              "--time-column", "sample", "-q"]
    assert main(common + ["-o", str(tmp_path / "serial.npz")]) == 0
    capsys.readouterr()
    assert main(common + ["-o", str(tmp_path / "par.npz"), "--workers", "2"]) == 0
    err = capsys.readouterr().err
    assert "--time-column's gaps are bridged in one stream; one process" in err
    assert len(err.strip().splitlines()) == 1
    a, b = load_result(tmp_path / "serial.npz"), load_result(tmp_path / "par.npz")
    assert np.array_equal(a.zero_lag, b.zero_lag) and np.array_equal(a.sample_numbers, k)
    assert np.array_equal(b.sample_numbers, k)


def test_the_read_error_guards_rejections_carry_across_the_cuts(turntable16):
    """A counter read error (one wrong sample) inside a later segment: the guard rejects the same
    samples in parallel as serially, and the outputs still agree."""
    raw, fs = turntable16
    raw = raw.copy()
    raw[45000] += 3000  # a mixed word read once
    ser = rlgdemod.demodulate(raw, fs=fs, counter_bits=16)
    assert ser.rejected.any()
    par = rdask.demodulate(raw, fs=fs, counter_bits=16, segment_samples=10000, workers=2)
    assert np.array_equal(par.rejected, ser.rejected)
    _assert_serial(par, ser)


def test_fs_is_required_and_checked_before_anything_is_written(tmp_path):
    """As rlgdemod.demodulate: no default sample rate (the record's rate is part of the record)."""
    counts = np.floor(400 * np.sin(2 * np.pi * 343 * np.arange(8000) / 4000)).astype(np.int64)
    with pytest.raises(TypeError, match="fs"):
        rdask.demodulate(counts)  # no fs
    with pytest.raises(rlgdemod.InputError, match="fs is required"):
        rdask.demodulate(counts, None, out=tmp_path / "out")
    with pytest.raises(rlgdemod.InputError, match="fs must be a positive sample rate in Hz"):
        rdask.demodulate(counts, 0.0, out=tmp_path / "out")
    assert not (tmp_path / "out").exists()


def test_fir_combination_as_in_demodulate_and_zero_lag_its_deprecated_name():
    counts = simulate("turntable", seconds=3.0, seed=4).counts
    kw = dict(fs=4000.0, method="rls", dither_hz=343.0, segment_samples=4096, scheduler="sync")
    ser = rlgdemod.demodulate(counts, fs=4000.0, method="rls", dither_hz=343.0,
                              fir_combination=True)
    par = rdask.demodulate(counts, fir_combination=True, **kw)
    _assert_serial(par, ser)
    with pytest.warns(DeprecationWarning, match="zero_lag= is deprecated: use fir_combination="):
        old = rdask.demodulate(counts, zero_lag=True, **kw)
    _assert_serial(old, ser)
    with pytest.raises(rlgdemod.InputError, match="give fir_combination= only"):
        rdask.demodulate(counts, zero_lag=True, fir_combination=True, **kw)


def test_on_a_cluster_the_tuning_candidates_run_on_the_workers_with_the_same_scores(turntable16,
                                                                                   cluster):
    """The configuration is the parallel run's serial part: kalman-iq tuning's candidates run on
    the idle workers (two parts here), and every candidate's score and likelihood are the serial
    tuning's, bit for bit, so the choice is."""
    from distributed import get_task_stream

    raw, fs = turntable16
    ser = rlgdemod.demodulate(raw, fs=fs, counter_bits=16)
    with get_task_stream(cluster) as stream:
        par = rdask.demodulate(da.from_array(raw, chunks=9000), fs=fs, counter_bits=16,
                               segment_samples=9000, client=cluster)
    keys = [str(t["key"]) for t in stream.data]
    assert sum("run_here" in k for k in keys) == 2  # kalman_iq_tuning.run_here, on a worker
    tuned, serial = par.settings[0]["tuning"], ser.settings[0]["tuning"]
    assert tuned["candidates"] == serial["candidates"] and tuned["chosen"] == serial["chosen"]
    _assert_serial(par, ser)
