"""The nodes' side of auv_sim's lock-step handshake (dhrta.util.lockstep), no ROS."""
import threading

from dhrta.util.lockstep import LockstepCounter


def make():
    acks = []
    return LockstepCounter("/n", acks.append, session=7), acks


def test_sent_is_reported_before_the_message_goes_out():
    c, acks = make()
    c.sending("/a/feedback")
    assert acks[-1].sent == {"/a/feedback": 1} and acks[-1].session == 7 and acks[-1].node == "/n"
    c.sending("/a/feedback")
    assert acks[-1].sent == {"/a/feedback": 2}


def test_received_counts_only_when_settled():
    c, acks = make()
    c.declare(["/a/result"])
    assert acks[-1].handled == {"/a/result": 0}
    c.receive("/a/result")
    c.receive("/a/result")
    assert c.pending()
    snap = c.snapshot()
    c.receive("/a/result")                  # after the snapshot: not yet reacted to
    c.settle(snap, stamp=12.5, wake=30.0)
    a = acks[-1]
    assert a.handled == {"/a/result": 2} and a.stamp == 12.5 and a.wake == 30.0
    assert c.pending()
    c.settle(sending="/a/dispatch")         # one report: the rest handled and the next message counted
    assert acks[-1].handled == {"/a/result": 3} and acks[-1].sent == {"/a/dispatch": 1}
    assert acks[-1].wake == 30.0 and not c.pending()


def test_stamp_never_goes_back_and_wake_can_be_cleared():
    c, acks = make()
    c.settle({}, stamp=10.0, wake=20.0)
    c.settle({}, stamp=5.0, wake=0.0)
    assert acks[-1].stamp == 10.0 and acks[-1].wake == 0.0


def test_hold_nests_and_is_released():
    c, acks = make()
    with c.hold():
        assert acks[-1].hold
        with c.hold():
            assert acks[-1].hold
        assert acks[-1].hold
    assert not acks[-1].hold
    c.hold_off()                            # an extra release never goes negative
    c.hold_on()
    assert acks[-1].hold


def test_thread_safe_counts():
    c, acks = make()

    def work():
        for _ in range(500):
            c.receive("/x")
            c.sending("/y")
    ts = [threading.Thread(target=work) for _ in range(4)]
    for t in ts:
        t.start()
    for t in ts:
        t.join()
    c.settle()
    assert acks[-1].handled == {"/x": 2000} and acks[-1].sent == {"/y": 2000}


def test_beat_repeats_the_latest_report_unchanged():
    c, acks = make()
    c.declare(["/a/result"])
    c.receive("/a/result")
    c.settle(stamp=3.0, wake=8.0, sending="/a/dispatch")
    n = len(acks)
    c.beat()
    assert len(acks) == n + 1 and acks[-1] == acks[-2]   # a sign of life, not a change
