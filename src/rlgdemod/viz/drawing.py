"""The report's figures drawn in a process of their own, while this one computes the next figure's
data: matplotlib's drawing is Python that holds the GIL, so drawn on the report's own thread it
starved the threads that compute the figures' data (rlgdemod.metrics.passes): on a 2 h record the
phasor's envelope took 8.5 s of wall clock for 2.9 s of CPU, waiting for the GIL at each of its
numpy calls.

:class:`Drawer` hands each figure (its name in :data:`rlgdemod.viz.figures.FIGURES` and its data)
to one of :data:`DRAWING_PROCESSES` child Pythons (``python -c "from rlgdemod.viz.drawing import
serve; serve()"``, started with the package's own ``sys.path``: a plain subprocess, so nothing of the caller's ``__main__`` is run
again, as multiprocessing's spawn would) and gets back the PNG bytes and the size in pixels: the
same bytes as drawing here (the same code, and ``figure_png`` renders with Agg whatever the
backend; a test compares them). The children import matplotlib while the report computes its
metrics, so their start costs no wall clock on a long record.

Drawn here instead, by :func:`draw_png` on the calling thread: records shorter than
:data:`DRAW_APART_FROM_SAMPLES` (there the child's start, about a second of CPU, would be the
report's longest part), a daemonic process (a Dask worker, a multiprocessing pool: they may not
have children), and every figure of a child that failed to start or died (the figure it was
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
import queue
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

#: Drawing processes: two, so that the last figures drawn, when every figure's data is ready,
#: are drawn on both cores (about 130 MB each).
DRAWING_PROCESSES = 2

_HEADER = struct.Struct("<Q")  # each message: its length, then a pickle
_STYLE = "\0style"  # the first message's tag: matplotlib's settings, not a figure's name


def draw_png(name: str, data: dict) -> tuple[bytes, tuple[int, int]]:
    """Figure ``name`` of :data:`rlgdemod.viz.figures.FIGURES` drawn from ``data``: its PNG bytes
    and its (width, height) in pixels."""
    figures = importlib.import_module("rlgdemod.viz.figures")  # needs matplotlib: at first use
    fig = figures.FIGURES[name][2](data)
    return figures.figure_png(fig), figures.pixel_size(fig)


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
        except (pickle.PicklingError, TypeError, AttributeError):  # an error that cannot go back
            _send(sink, ("error", RuntimeError(f"{type(reply[1]).__name__}: {reply[1]}")))


class _Gone(Exception):
    """The child is gone: draw the figure here."""


class _Child:
    """One drawing process, with a thread that sends it figures (a send blocks while the child
    draws: never the caller's thread) and one that reads its replies, in order."""

    def __init__(self, style: dict):
        env = dict(os.environ)
        env["PYTHONPATH"] = os.pathsep.join(p for p in sys.path if p)  # this rlgdemod, not another
        env.setdefault("MPLBACKEND", "Agg")
        self.proc = subprocess.Popen(
            [sys.executable, "-c", "from rlgdemod.viz.drawing import serve; serve()"],
            stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, env=env)
        self.pending: deque = deque()  # futures sent, in order, replies not yet read
        self.lock = threading.Lock()
        self.gone = False  # its output ended
        self.outbox: queue.SimpleQueue = queue.SimpleQueue()
        # the caller's matplotlib settings first, so that its figures are the ones drawn here
        self.outbox.put((_STYLE, style))
        self.sender = threading.Thread(target=self._send_all, name="rlgdemod-drawer-send",
                                       daemon=True)
        self.reader = threading.Thread(target=self._read_all, name="rlgdemod-drawer-read",
                                       daemon=True)
        self.sender.start()
        self.reader.start()

    def put(self, message, future: Future) -> bool:
        """Queue a figure; False when the child is gone (then draw it here)."""
        with self.lock:
            if self.gone:
                return False
            self.pending.append(future)
        self.outbox.put(message)
        return True

    def load(self) -> int:
        return len(self.pending)

    def _send_all(self) -> None:
        while (message := self.outbox.get()) is not None:
            try:
                _send(self.proc.stdin, message)
            except (OSError, ValueError, pickle.PicklingError, TypeError, AttributeError):
                break  # the child is gone, or the message cannot go: end it, draw here
        try:
            self.proc.stdin.close()  # the child ends after its last figure
        except OSError:
            pass

    def _read_all(self) -> None:
        while True:
            reply = _receive(self.proc.stdout)
            with self.lock:
                if reply is None:  # the child ended: every figure still pending is drawn here
                    self.gone = True
                    while self.pending:
                        self.pending.popleft().set_exception(_Gone())
                    return
                done = self.pending.popleft()
            if reply[0] == "ok":
                done.set_result((reply[1], reply[2]))
            else:
                done.set_exception(reply[1])

    def end(self) -> None:
        self.outbox.put(None)
        self.sender.join()
        try:
            self.proc.wait(timeout=30)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            self.proc.wait()
        self.reader.join()  # it has read the end of the child's output
        self.proc.stdout.close()


class Drawer:
    """Figures drawn in ``processes`` child processes (``apart=True``, where possible) or here.

    ``submit(name, data)`` gives a handle whose ``result()`` is :func:`draw_png`'s, or raises what
    drawing raised; each figure goes to the child with the fewest pending; leaving the ``with``
    block ends the children."""

    def __init__(self, apart: bool, processes: int = DRAWING_PROCESSES):
        self._children: list[_Child] = []
        if apart and sys.executable and not multiprocessing.current_process().daemon:
            style = importlib.import_module("rlgdemod.viz.figures").style()
            for _ in range(max(1, int(processes))):
                try:
                    self._children.append(_Child(style))
                except OSError:  # no child can start here: drawn here
                    break

    @property
    def apart(self) -> bool:
        """Whether figures go to a child (False once every child is gone)."""
        return any(not c.gone for c in self._children)

    def submit(self, name: str, data: dict) -> _Figure:
        future: Future = Future()
        for child in sorted((c for c in self._children if not c.gone), key=_Child.load):
            if child.put((name, data), future):
                return _Figure(name, data, future)
        try:
            future.set_result(draw_png(name, data))
        except Exception as exc:
            future.set_exception(exc)
        return _Figure(name, data, future)

    def __enter__(self) -> Drawer:
        return self

    def __exit__(self, *exc) -> None:
        children, self._children = self._children, []
        for child in children:
            child.end()


class _Figure:
    """A figure being drawn: ``result()`` is ``(png bytes, (width, height))``."""

    def __init__(self, name: str, data: dict, future: Future):
        self._name, self._data, self._future = name, data, future

    def result(self) -> tuple[bytes, tuple[int, int]]:
        try:
            return self._future.result()
        except _Gone:
            return draw_png(self._name, self._data)
