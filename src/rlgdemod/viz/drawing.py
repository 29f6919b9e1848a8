"""The report's figures drawn in a process of their own, while this one computes the next figure's
data: matplotlib's drawing is Python that holds the GIL, so drawn on the report's own thread it
starved the threads that compute the figures' data (rlgdemod.metrics.passes): on a 2 h record the
phasor's envelope took 8.5 s of wall clock for 2.9 s of CPU, waiting for the GIL at each of its
numpy calls.

:class:`Drawer` hands each figure (its name in :data:`rlgdemod.viz.figures.FIGURES` and its data)
to a child Python (``python -c "from rlgdemod.viz.drawing import serve; serve()"``, started with
the package's own ``sys.path``: a plain subprocess, so nothing of the caller's ``__main__`` is run
again, as multiprocessing's spawn would) and gets back the PNG bytes and the size in pixels: the
same bytes as drawing here (the same code, and ``figure_png`` renders with Agg whatever the
backend; a test compares them). The child imports matplotlib while the report computes its
metrics, so its start costs no wall clock on a long record.

Drawn here instead, by :func:`draw_png` on the calling thread: records shorter than
:data:`DRAW_APART_FROM_SAMPLES` (there the child's start, about a second of CPU, would be the
report's longest part), a daemonic process (a Dask worker, a multiprocessing pool: they may not
have children), and every figure after the child failed to start or died (the figure it was
drawing too: nothing is lost, only the time).

Examples
--------
>>> with Drawer(apart=False) as drawer:   # drawn here: a record of a few seconds
...     drawer.apart
False
"""

from __future__ import annotations

import importlib
import multiprocessing
import os
import pickle
import struct
import subprocess
import sys
import threading
from collections import deque
from concurrent.futures import Future

__all__ = ["Drawer", "draw_png", "serve", "DRAW_APART_FROM_SAMPLES"]

#: Records of at least this many samples (per gyro) have their figures drawn in a child process
#: (about 17 min at 4 kHz: there the metrics take seconds, longer than the child's start).
DRAW_APART_FROM_SAMPLES = 1 << 22

_HEADER = struct.Struct("<Q")  # each message: its length, then a pickle
_STYLE = "\0style"  # the first message's tag: matplotlib's settings, not a figure's name


def draw_png(name: str, data: dict) -> tuple[bytes, tuple[int, int]]:
    """Figure ``name`` of :data:`rlgdemod.viz.figures.FIGURES` drawn from ``data``: its PNG bytes
    and its (width, height) in pixels."""
    figures = importlib.import_module("rlgdemod.viz.figures")  # needs matplotlib: at first use
    fig = figures.FIGURES[name][2](data)
    w, h = (int(round(v)) for v in fig.get_size_inches() * figures.DPI)
    return figures.figure_png(fig), (w, h)


def _send(stream, obj) -> None:
    payload = pickle.dumps(obj, protocol=pickle.HIGHEST_PROTOCOL)
    stream.write(_HEADER.pack(len(payload)))
    stream.write(payload)
    stream.flush()


def _receive(stream):
    """The next message, or None at the end of the stream."""
    head = stream.read(_HEADER.size)
    if len(head) < _HEADER.size:
        return None
    (size,) = _HEADER.unpack(head)
    payload = stream.read(size)
    if len(payload) < size:
        return None
    return pickle.loads(payload)


def serve() -> None:
    """The child's loop: the caller's matplotlib settings first, then ``(name, data)`` in and
    ``("ok", png, size)`` or ``("error", exception)`` out, one figure at a time, until its input
    closes."""
    source, sink = sys.stdin.buffer, sys.stdout.buffer
    sys.stdout = sys.stderr  # a stray print must not corrupt the replies
    figures = importlib.import_module("rlgdemod.viz.figures")  # matplotlib, before any figure
    while (message := _receive(source)) is not None:
        if message[0] == _STYLE:  # the caller's matplotlib settings: no reply
            figures.set_style(message[1])
            continue
        try:
            reply = ("ok", *draw_png(*message))
        except Exception as exc:  # the caller re-raises it, as if drawn there
            reply = ("error", exc)
        try:
            _send(sink, reply)
        except pickle.PicklingError:
            _send(sink, ("error", RuntimeError(f"{type(reply[1]).__name__}: {reply[1]}")))


class _Gone(Exception):
    """The child is gone: draw the figure here."""


class Drawer:
    """Figures drawn in a child process (``apart=True``, where possible) or here.

    ``submit(name, data)`` gives a handle whose ``result()`` is :func:`draw_png`'s, or raises what
    drawing raised; leaving the ``with`` block ends the child."""

    def __init__(self, apart: bool):
        self._proc = None
        self._pending: deque = deque()
        self._lock = threading.Lock()
        self._gone = False  # the child's output ended (set by the reader)
        if apart and sys.executable and not multiprocessing.current_process().daemon:
            self._start()

    @property
    def apart(self) -> bool:
        """Whether figures go to the child (False once it is gone)."""
        return self._proc is not None and not self._gone

    def _start(self) -> None:
        env = dict(os.environ)
        env["PYTHONPATH"] = os.pathsep.join(p for p in sys.path if p)  # this rlgdemod, not another
        env.setdefault("MPLBACKEND", "Agg")
        try:
            self._proc = subprocess.Popen(
                [sys.executable, "-c", "from rlgdemod.viz.drawing import serve; serve()"],
                stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, env=env)
        except OSError:
            self._proc = None
            return
        try:  # the caller's matplotlib settings first, so its figures are the ones drawn here
            _send(self._proc.stdin, (_STYLE, importlib.import_module("rlgdemod.viz.figures").style()))
        except (OSError, ValueError, pickle.PicklingError, AttributeError, TypeError):
            self._end(reader=False)
            return
        self._reader = threading.Thread(target=self._read_replies, name="rlgdemod-drawer",
                                        daemon=True)
        self._reader.start()

    def _read_replies(self) -> None:
        proc = self._proc
        while True:
            reply = _receive(proc.stdout)
            with self._lock:
                if reply is None:  # the child ended: every figure still pending is drawn here
                    self._gone = True
                    while self._pending:
                        self._pending.popleft().set_exception(_Gone())
                    return
                done = self._pending.popleft()
            if reply[0] == "ok":
                done.set_result((reply[1], reply[2]))
            else:
                done.set_exception(reply[1])

    def submit(self, name: str, data: dict) -> _Figure:
        future: Future = Future()
        if self._proc is not None:
            with self._lock:
                queued = not self._gone
                if queued:
                    self._pending.append(future)
            if queued:
                # sent without the lock (only this thread sends, so replies come in this order):
                # a send blocks while the child draws, and the reader must stay free meanwhile
                try:
                    _send(self._proc.stdin, (name, data))
                except (OSError, ValueError):
                    pass  # the child is gone: the reader fails this figure over to here
                return _Figure(name, data, future)
        try:
            future.set_result(draw_png(name, data))
        except Exception as exc:
            future.set_exception(exc)
        return _Figure(name, data, future)

    def _end(self, reader: bool = True) -> None:
        proc, self._proc = self._proc, None
        if proc is None:
            return
        try:
            proc.stdin.close()
        except OSError:
            pass
        try:
            proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()
        if reader:
            self._reader.join()  # it has read the end of the child's output
        proc.stdout.close()

    def __enter__(self) -> Drawer:
        return self

    def __exit__(self, *exc) -> None:
        self._end()


class _Figure:
    """A figure being drawn: ``result()`` is ``(png bytes, (width, height))``."""

    def __init__(self, name: str, data: dict, future: Future):
        self._name, self._data, self._future = name, data, future

    def result(self) -> tuple[bytes, tuple[int, int]]:
        try:
            return self._future.result()
        except _Gone:
            return draw_png(self._name, self._data)
