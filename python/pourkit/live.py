"""Live trackers: poses received over the network on a background thread and fed to
:meth:`pourkit.World.feed_pose` as they arrive.

Two receivers, each a socket and a thread of its own, started by ``with`` (or :meth:`start`)
and stopped by leaving it (or :meth:`stop`):

- :class:`OpenTrackReceiver`: opentrack's *UDP over network* output, one container. Each
  datagram is 48 bytes, six little-endian doubles ``x, y, z`` (cm) and ``yaw, pitch, roll``
  (degrees), in that order (opentrack's ``Axis`` enum, ``api/plugin-api.hpp``, and its wiki's
  *UDP Protocol* page). See :func:`opentrack_pose` for the conversion to pourkit's Y-up metres
  and x, y, z, w quaternions.
- :class:`JsonPoseReceiver`: pourkit's own format, JSON lines over UDP (one or more lines a
  datagram) or TCP (a stream of lines, any number of senders). Each line is one object::

      {"id": "cup", "time": 1.25, "position": [0.1, 0.2, 0.0], "rotation": [0, 0, 0, 1]}

  ``id`` names a container (by default the world's containers by their names), ``position``
  is m, absolute, ``rotation`` a unit quaternion x, y, z, w (optional: identity), ``time`` s
  on the world's clock (optional; used only with ``sender_time=True``). UTF-8, one line at
  most 64 KiB.

Each pose is stamped with its arrival time, ``clock()`` (by default the world's time when the
receiver started plus the wall time since: right for a world stepped in real time), unless the
sender's own time is asked for. What arrives malformed (not 48 bytes, not JSON, an unknown id,
a missing or non-finite number) is dropped and counted as ``malformed``; a pose the world
refuses (time going back, a zero quaternion) is dropped and counted as ``refused``; nothing
of either is applied. A receiver thread may feed while another thread steps: the world locks
itself per call.
"""

from __future__ import annotations

import json
import math
import selectors
import socket
import struct
import threading
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from types import TracebackType
from typing import Literal

from pourkit._core import ContainerId, World

#: opentrack's default UDP port.
OPENTRACK_PORT = 4242
#: The longest JSON line taken, bytes.
MAX_LINE = 65536
#: One opentrack datagram: six little-endian doubles.
OPENTRACK_PACKET = struct.Struct("<6d")

Vec3 = tuple[float, float, float]
Quat = tuple[float, float, float, float]


@dataclass(frozen=True)
class ReceiverStats:
    """What a receiver has done so far: poses ``applied``, packets or lines ``malformed`` and
    poses ``refused`` by the world (both dropped), and the last reason one was dropped."""

    applied: int
    malformed: int
    refused: int
    last_error: str | None

    @property
    def handled(self) -> int:
        """Every pose or packet taken in, applied or dropped."""
        return self.applied + self.malformed + self.refused


def opentrack_pose(
    values: Sequence[float], origin: Vec3 = (0.0, 0.0, 0.0), signs: Sequence[float] = (1.0,) * 6
) -> tuple[Vec3, Quat]:
    """One opentrack sample ``(x, y, z, yaw, pitch, roll)`` (cm, degrees) as pourkit's
    ``(position m, rotation x, y, z, w)``.

    Each value is first multiplied by its entry of ``signs`` (flip an axis here, or with
    opentrack's own *invert* options). The position is taken along pourkit's axes (X right,
    Y up, Z toward the viewer), divided by 100, plus ``origin`` (m, absolute: where
    opentrack's zero is in the scene). The rotation is opentrack's order, yaw, then pitch,
    then roll, as intrinsic Tait–Bryan angles (``compat/euler.cpp``: ``euler_to_rmat``), each
    about pourkit's axes by the right-hand rule: yaw about +Y (positive turns toward -X,
    anticlockwise seen from above), pitch about the turned +X (positive lifts a -Z facing nose),
    roll about the turned +Z; that is ``q = q_y(yaw) q_x(pitch) q_z(roll)``, SciPy's
    ``Rotation.from_euler("YXZ", [yaw, pitch, roll], degrees=True)``. Raises ``ValueError`` for
    anything but six finite numbers."""
    if len(values) != 6 or len(signs) != 6:
        raise ValueError(f"an opentrack sample is six numbers, got {len(values)} (and {len(signs)} signs)")
    x, y, z, yaw, pitch, roll = (float(v) * float(s) for v, s in zip(values, signs))
    if not all(math.isfinite(v) for v in (x, y, z, yaw, pitch, roll)):
        raise ValueError(f"an opentrack sample must be finite, got {tuple(values)}")
    position = (origin[0] + x / 100.0, origin[1] + y / 100.0, origin[2] + z / 100.0)
    hy, hp, hr = (math.radians(a) / 2.0 for a in (yaw, pitch, roll))
    qy = (0.0, math.sin(hy), 0.0, math.cos(hy))
    qp = (math.sin(hp), 0.0, 0.0, math.cos(hp))
    qr = (0.0, 0.0, math.sin(hr), math.cos(hr))
    return position, _mul(_mul(qy, qp), qr)


def _mul(a: Quat, b: Quat) -> Quat:
    """The Hamilton product ``a b`` of two x, y, z, w quaternions."""
    ax, ay, az, aw = a
    bx, by, bz, bw = b
    return (
        aw * bx + ax * bw + ay * bz - az * by,
        aw * by - ax * bz + ay * bw + az * bx,
        aw * bz + ax * by - ay * bx + az * bw,
        aw * bw - ax * bx - ay * by - az * bz,
    )


class _Malformed(ValueError):
    """A packet or line that is not a pose."""


class PoseReceiver:
    """What both receivers share: a socket bound to ``host``:``port`` (0 picks a free port;
    :attr:`address` says which), a background thread that reads it, the counts
    (:meth:`stats`) and :meth:`wait_for`. Subclasses turn a datagram or a line into poses."""

    def __init__(
        self,
        world: World,
        *,
        host: str,
        port: int,
        transport: Literal["udp", "tcp"],
        clock: Callable[[], float] | None,
    ) -> None:
        if transport not in ("udp", "tcp"):
            raise ValueError(f"transport must be 'udp' or 'tcp', got {transport!r}")
        self.world = world
        self.transport = transport
        kind = socket.SOCK_DGRAM if transport == "udp" else socket.SOCK_STREAM
        self._socket = socket.socket(socket.AF_INET, kind)
        if transport == "udp":
            self._socket.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 1 << 20)
        else:
            self._socket.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        try:
            self._socket.bind((host, port))
            if transport == "tcp":
                self._socket.listen()
        except OSError:
            self._socket.close()
            raise
        self._socket.setblocking(False)
        self._clock = clock
        self._lock = threading.Condition()
        self._applied = self._malformed = self._refused = 0
        self._last_error: str | None = None
        self._wake_read, self._wake_write = socket.socketpair()
        self._thread: threading.Thread | None = None
        self._stopping = False

    @property
    def address(self) -> tuple[str, int]:
        """The (host, port) the receiver listens on."""
        host, port = self._socket.getsockname()[:2]
        return str(host), int(port)

    def start(self) -> PoseReceiver:
        """Starts the background thread (once); returns the receiver."""
        if self._thread is not None:
            raise RuntimeError("the receiver was already started")
        if self._clock is None:
            start_world, start_wall = self.world.time, time.monotonic()
            self._clock = lambda: start_world + (time.monotonic() - start_wall)
        self._thread = threading.Thread(target=self._run, name=f"pourkit {type(self).__name__}", daemon=True)
        self._thread.start()
        return self

    def stop(self, timeout: float = 5.0) -> None:
        """Stops the thread (waking it at once) and closes the sockets; again, does nothing."""
        if self._stopping:
            return
        self._stopping = True
        if self._thread is not None:
            self._wake_write.send(b"x")
            self._thread.join(timeout)
        for s in (self._socket, self._wake_read, self._wake_write):
            s.close()

    def __enter__(self) -> PoseReceiver:
        return self.start()

    def __exit__(
        self, kind: type[BaseException] | None, error: BaseException | None, traceback: TracebackType | None
    ) -> None:
        self.stop()

    def stats(self) -> ReceiverStats:
        """The counts now."""
        with self._lock:
            return ReceiverStats(self._applied, self._malformed, self._refused, self._last_error)

    def wait_for(self, handled: int, timeout: float) -> bool:
        """Waits until ``handled`` poses or packets have been taken in (applied or dropped), at
        most ``timeout`` s; returns whether they were."""
        with self._lock:
            return self._lock.wait_for(lambda: self._applied + self._malformed + self._refused >= handled, timeout)

    def _count(self, applied: int = 0, malformed: int = 0, refused: int = 0, error: str | None = None) -> None:
        with self._lock:
            self._applied += applied
            self._malformed += malformed
            self._refused += refused
            if error is not None:
                self._last_error = error
            self._lock.notify_all()

    def _feed(self, container: ContainerId, stamp: float, position: Vec3, rotation: Quat) -> None:
        try:
            self.world.feed_pose(container, stamp, position, rotation)
        except (ValueError, KeyError, TypeError) as e:
            self._count(refused=1, error=f"refused: {e}")
        else:
            self._count(applied=1)

    def _datagram(self, data: bytes, stamp: float) -> None:
        raise NotImplementedError

    def _line(self, line: bytes, stamp: float) -> None:
        raise NotImplementedError

    def _run(self) -> None:
        with selectors.DefaultSelector() as selector:
            selector.register(self._wake_read, selectors.EVENT_READ)
            selector.register(self._socket, selectors.EVENT_READ)
            buffers: dict[socket.socket, bytearray] = {}
            while not self._stopping:
                for key, _ in selector.select():
                    s = key.fileobj
                    assert isinstance(s, socket.socket)
                    if s is self._wake_read:
                        return
                    if s is self._socket and self.transport == "udp":
                        self._receive_datagrams()
                    elif s is self._socket:
                        connection, _ = self._socket.accept()
                        connection.setblocking(False)
                        selector.register(connection, selectors.EVENT_READ)
                        buffers[connection] = bytearray()
                    elif not self._receive_stream(s, buffers[s]):
                        selector.unregister(s)
                        del buffers[s]
                        s.close()
            for connection in buffers:
                connection.close()

    def _stamp(self) -> float:
        assert self._clock is not None
        return self._clock()

    def _receive_datagrams(self) -> None:
        while True:
            try:
                data = self._socket.recv(MAX_LINE + 1)
            except BlockingIOError:
                return
            self._datagram(data, self._stamp())

    def _receive_stream(self, connection: socket.socket, buffer: bytearray) -> bool:
        """Reads what a TCP sender sent; feeds each whole line. False once it closed."""
        try:
            data = connection.recv(1 << 16)
        except BlockingIOError:
            return True
        except OSError:
            data = b""
        buffer += data
        while (end := buffer.find(b"\n")) >= 0:
            line = bytes(buffer[:end])
            del buffer[: end + 1]
            self._line(line, self._stamp())
        if len(buffer) > MAX_LINE:
            buffer.clear()
            self._count(malformed=1, error=f"malformed: a line longer than {MAX_LINE} bytes")
        if not data and buffer.strip():
            self._line(bytes(buffer), self._stamp())
        return bool(data)


class OpenTrackReceiver(PoseReceiver):
    """Receives opentrack's *UDP over network* output and feeds it to ``container``, each
    sample converted by :func:`opentrack_pose` (``origin``, ``signs``) and stamped with its
    arrival time ``clock()``. Datagrams that are not 48 bytes of six finite doubles are
    counted as malformed and dropped."""

    def __init__(
        self,
        world: World,
        container: ContainerId,
        *,
        host: str = "127.0.0.1",
        port: int = OPENTRACK_PORT,
        origin: Vec3 = (0.0, 0.0, 0.0),
        signs: Sequence[float] = (1.0,) * 6,
        clock: Callable[[], float] | None = None,
    ) -> None:
        super().__init__(world, host=host, port=port, transport="udp", clock=clock)
        self.container = container
        self.origin = origin
        self.signs = tuple(signs)

    def _datagram(self, data: bytes, stamp: float) -> None:
        if len(data) != OPENTRACK_PACKET.size:
            self._count(malformed=1, error=f"malformed: {len(data)} bytes, not {OPENTRACK_PACKET.size}")
            return
        try:
            position, rotation = opentrack_pose(OPENTRACK_PACKET.unpack(data), self.origin, self.signs)
        except ValueError as e:
            self._count(malformed=1, error=f"malformed: {e}")
            return
        self._feed(self.container, stamp, position, rotation)


class JsonPoseReceiver(PoseReceiver):
    """Receives pourkit's JSON lines (see the module's docs) over ``transport`` (``'udp'`` or
    ``'tcp'``) and feeds each pose to the container its ``id`` names in ``targets`` (default:
    the world's containers by their names, as they are when the receiver is made), stamped with its arrival time ``clock()``, or with
    its own ``time`` if ``sender_time``."""

    def __init__(
        self,
        world: World,
        targets: Mapping[str, ContainerId] | None = None,
        *,
        host: str = "127.0.0.1",
        port: int = 0,
        transport: Literal["udp", "tcp"] = "udp",
        sender_time: bool = False,
        clock: Callable[[], float] | None = None,
    ) -> None:
        super().__init__(world, host=host, port=port, transport=transport, clock=clock)
        self.targets = dict(targets) if targets is not None else {world.container_name(c): c for c in world.containers()}
        self.sender_time = sender_time

    def _datagram(self, data: bytes, stamp: float) -> None:
        if len(data) > MAX_LINE:
            self._count(malformed=1, error=f"malformed: a datagram longer than {MAX_LINE} bytes")
            return
        for line in data.split(b"\n"):
            if line.strip():
                self._line(line, stamp)

    def _line(self, line: bytes, stamp: float) -> None:
        try:
            container, time_, position, rotation = self._parse(line)
        except _Malformed as e:
            self._count(malformed=1, error=f"malformed: {e}")
            return
        self._feed(container, time_ if self.sender_time else stamp, position, rotation)

    def _parse(self, line: bytes) -> tuple[ContainerId, float, Vec3, Quat]:
        try:
            message = json.loads(line)
        except (UnicodeDecodeError, ValueError) as e:
            raise _Malformed(f"not JSON: {e}") from None
        if not isinstance(message, dict):
            raise _Malformed(f"not a JSON object: {line[:80]!r}")
        name = message.get("id")
        if not isinstance(name, str) or name not in self.targets:
            raise _Malformed(f"id {name!r} names no container (known: {', '.join(self.targets)})")
        position = _finite(message.get("position"), 3, "position")
        rotation = _finite(message.get("rotation", [0.0, 0.0, 0.0, 1.0]), 4, "rotation")
        time_ = float("nan")
        if self.sender_time:
            time_ = _finite([message.get("time")], 1, "time")[0]
        x, y, z = position
        qx, qy, qz, qw = rotation
        return self.targets[name], time_, (x, y, z), (qx, qy, qz, qw)


def _finite(value: object, n: int, name: str) -> tuple[float, ...]:
    if not isinstance(value, list) or len(value) != n:
        raise _Malformed(f"{name} must be {'a number' if n == 1 else f'an array of {n} numbers'}, got {value!r}")
    if not all(isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v) for v in value):
        raise _Malformed(f"{name} must be finite numbers, got {value!r}")
    return tuple(float(v) for v in value)
