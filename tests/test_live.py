"""Live trackers over loopback: opentrack's UDP output and pourkit's JSON lines, each with a
sender in the test; poses applied in order, malformed ones counted and dropped, a receiver
feeding while the main thread steps. Every wait is bounded by a timeout, none sleeps."""

from __future__ import annotations

import json
import math
import socket
import struct
import threading
from collections.abc import Iterator

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import pourkit
from pourkit import live

#: Poses each run sends.
N = 1000
#: Sent between two waits for the receiver (so no loopback buffer can overflow).
BATCH = 100
#: The longest any wait may take, s: a bound, not a time the test sleeps.
TIMEOUT = 20.0


def cup_world() -> tuple[pourkit.World, pourkit.ContainerId]:
    world = pourkit.World()
    return world, world.add_container(pourkit.Cup(0.04, 0.1), name="cup", max_extrapolation=0.0)


class StepClock:
    """A clock for arrival stamps: k ms at the k-th pose, whatever the wall time."""

    def __init__(self) -> None:
        self.k = -1

    def __call__(self) -> float:
        self.k += 1
        return self.k * 1e-3


def send_all(receiver: live.PoseReceiver, packets: list[bytes], expected_before: int = 0) -> None:
    """Sends ``packets`` as UDP datagrams in batches, each batch waited for."""
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as sender:
        for start in range(0, len(packets), BATCH):
            for packet in packets[start : start + BATCH]:
                sender.sendto(packet, receiver.address)
            done = expected_before + min(start + BATCH, len(packets))
            assert receiver.wait_for(done, TIMEOUT), receiver.stats()


def ramp_of(world: pourkit.World, cup: pourkit.ContainerId) -> Iterator[tuple[float, float]]:
    """(time, x of the cup) stepping 1 ms at a time through the ramp's N samples."""
    for _ in range(N - 1):
        world.step(1e-3)
        yield world.time, float(world.pose(cup)[0][0])


def test_opentrack_conversion_matches_scipy_intrinsic_yaw_pitch_roll() -> None:
    rng = np.random.default_rng(3)
    for _ in range(50):
        x, y, z = rng.uniform(-50, 50, 3)
        yaw, pitch, roll = rng.uniform(-180, 180), rng.uniform(-89, 89), rng.uniform(-180, 180)
        position, rotation = live.opentrack_pose((x, y, z, yaw, pitch, roll), origin=(1.0, 2.0, 3.0))
        assert position == pytest.approx((1.0 + x / 100, 2.0 + y / 100, 3.0 + z / 100), abs=1e-12)
        expected = Rotation.from_euler("YXZ", [yaw, pitch, roll], degrees=True).as_quat()
        assert abs(float(np.dot(rotation, expected))) == pytest.approx(1.0, abs=1e-12)
    # A quarter turn of yaw turns the -Z facing nose toward -X (anticlockwise seen from above).
    _, q = live.opentrack_pose((0, 0, 0, 90, 0, 0))
    assert Rotation.from_quat(q).apply([0.0, 0.0, -1.0]) == pytest.approx([-1.0, 0.0, 0.0], abs=1e-12)
    _, q = live.opentrack_pose((0, 0, 0, 0, 30, 0))
    assert Rotation.from_quat(q).apply([0.0, 0.0, -1.0])[1] == pytest.approx(0.5)
    _, flipped = live.opentrack_pose((1, 0, 0, 90, 0, 0), signs=(-1, 1, 1, -1, 1, 1))
    assert Rotation.from_quat(flipped).apply([0.0, 0.0, -1.0]) == pytest.approx([1.0, 0.0, 0.0], abs=1e-12)
    with pytest.raises(ValueError, match="finite"):
        live.opentrack_pose((0, 0, math.nan, 0, 0, 0))


def test_opentrack_receiver_applies_1000_poses_in_order_and_drops_malformed_packets() -> None:
    world, cup = cup_world()
    good = [struct.pack("<6d", k * 0.01, 15.0, 0.0, 0.0, 0.0, 0.0) for k in range(N)]
    bad = [b"", b"\x00" * 47, b"\x00" * 49, struct.pack("<6d", 0, 0, math.nan, 0, 0, 0), struct.pack("<6d", math.inf, 0, 0, 0, 0, 0)]
    packets = list(good)
    for i, packet in enumerate(bad):
        packets.insert(100 * (i + 1) + i, packet)
    with live.OpenTrackReceiver(world, cup, port=0, origin=(0.0, 0.0, 0.0), clock=StepClock()) as receiver:
        send_all(receiver, packets)
        stats = receiver.stats()
    assert (stats.applied, stats.malformed, stats.refused) == (N, len(bad), 0), stats
    assert stats.last_error is not None and "malformed" in stats.last_error
    # Stamped 1 ms apart (the clock ticks on every datagram, the bad ones too): the world
    # follows the ramp x = k × 0.1 mm, rising, never back.
    xs = [x for _, x in ramp_of(world, cup)]
    assert np.all(np.diff(xs) >= 0) and xs[-1] > 0.09
    world.step(0.1)  # past the last stamp and the extrapolation: the last pose sent holds
    assert float(world.pose(cup)[0][0]) == pytest.approx((N - 1) * 1e-4, abs=1e-6)
    assert float(world.pose(cup)[0][1]) == pytest.approx(0.15)


def json_line(k: int, **extra: object) -> bytes:
    return json.dumps({"id": "cup", "time": k * 1e-3, "position": [k * 1e-4, 0.1, 0.0], "rotation": [0, 0, 0, 1], **extra}).encode()


MALFORMED = [
    b"not json",
    b"[1, 2, 3]",
    json.dumps({"id": "mug", "position": [0, 0, 0]}).encode(),
    json.dumps({"id": "cup"}).encode(),
    json.dumps({"id": "cup", "position": [0, 0]}).encode(),
    json.dumps({"id": "cup", "position": [0, "a", 0]}).encode(),
    b'{"id": "cup", "position": [NaN, 0, 0], "time": 1.0}',
    json.dumps({"id": "cup", "position": [0, 0, 0], "rotation": [0, 0, 1]}).encode(),
    json.dumps({"id": "cup", "position": [0, 0, 0]}).encode(),  # no time, and sender_time
    b"\xff\xfe",
]


def test_json_receiver_over_udp_applies_1000_poses_in_order_with_their_own_times() -> None:
    world, cup = cup_world()
    packets = [json_line(k) for k in range(N)]
    for i, line in enumerate(MALFORMED):
        packets.insert(90 * (i + 1), line)
    refused = json_line(5)  # time going back: the world refuses it, nothing changes
    with live.JsonPoseReceiver(world, sender_time=True) as receiver:
        send_all(receiver, packets)
        send_all(receiver, [refused], expected_before=len(packets))
        stats = receiver.stats()
    assert (stats.applied, stats.malformed, stats.refused) == (N, len(MALFORMED), 1), stats
    for t, x in ramp_of(world, cup):
        assert x == pytest.approx(t * 0.1, abs=1e-6)


def test_json_receiver_over_tcp_takes_lines_split_anywhere_from_two_senders() -> None:
    world, cup = cup_world()
    beaker = world.add_container(pourkit.Beaker(0.045, 0.1), name="beaker", position=(0.3, 0.0, 0.0))
    stream = b"".join(json_line(k) + b"\n" for k in range(N)) + b"garbage\n"
    with live.JsonPoseReceiver(world, transport="tcp", sender_time=True) as receiver:
        with socket.create_connection(receiver.address, timeout=TIMEOUT) as a:
            for start in range(0, len(stream), 777):  # pieces that cut lines in two
                a.sendall(stream[start : start + 777])
            assert receiver.wait_for(N + 1, TIMEOUT), receiver.stats()
        with socket.create_connection(receiver.address, timeout=TIMEOUT) as b:
            b.sendall(json.dumps({"id": "beaker", "time": 0.5, "position": [0.3, 0.05, 0.0]}).encode())
        assert receiver.wait_for(N + 2, TIMEOUT), receiver.stats()  # the last line ends at close
        stats = receiver.stats()
    assert (stats.applied, stats.malformed, stats.refused) == (N + 1, 1, 0), stats
    for t, x in ramp_of(world, cup):
        assert x == pytest.approx(t * 0.1, abs=1e-6)
    assert float(world.pose(beaker)[0][1]) == pytest.approx(0.05)


def test_a_receiver_feeds_while_the_main_thread_steps() -> None:
    world, cup = cup_world()
    world.add_tap((0.0, 0.35, 0.0), flow_rate=30 * pourkit.ML)
    errors: list[BaseException] = []
    with live.JsonPoseReceiver(world, clock=lambda: world.time) as receiver:

        def sender() -> None:
            try:
                send_all(receiver, [json_line(k) for k in range(N)])
            except BaseException as e:  # noqa: BLE001 - handed to the main thread
                errors.append(e)

        thread = threading.Thread(target=sender)
        thread.start()
        steps = 0
        while thread.is_alive() or steps < 10:
            world.step(1 / 240)
            steps += 1
            assert world.ledger().relative_imbalance < 1e-12
        thread.join(TIMEOUT)
        stats = receiver.stats()
    assert not errors, errors
    # Stamped with the world's time as each arrived: never back, so every one applies.
    assert (stats.applied, stats.malformed, stats.refused) == (N, 0, 0), stats
    world.step(0.1)  # past every stamp and the extrapolation: the last pose sent holds
    assert float(world.pose(cup)[0][0]) == pytest.approx((N - 1) * 1e-4, abs=1e-6)


def test_receivers_stop_at_once_and_refuse_a_second_start() -> None:
    world, cup = cup_world()
    receiver = live.OpenTrackReceiver(world, cup, port=0).start()
    with pytest.raises(RuntimeError, match="already started"):
        receiver.start()
    receiver.stop()
    receiver.stop()  # a second stop does nothing
    assert receiver._thread is not None and not receiver._thread.is_alive()
    with pytest.raises(ValueError, match="transport"):
        live.JsonPoseReceiver(world, transport="sctp")  # type: ignore[arg-type]
