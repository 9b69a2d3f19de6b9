"""The world's lockstep table: who blocks, registration, expiry, bad acks."""
import threading
import time

import pytest

from wall_building.sim.lockstep import Lockstep


def test_no_consumer_never_blocks():
    assert Lockstep(1.0).blocking(123.0) == []


def test_consumer_blocks_beyond_its_lag_and_ack_releases():
    ls = Lockstep(5.0)
    assert ls.ack('cam', 1.0, 0.1, True, now_real=0.0) == ''
    assert ls.blocking(1.1) == []
    assert ls.blocking(1.105) == ['cam']
    ls.ack('cam', 1.2, 0.1, True, now_real=0.1)
    assert ls.blocking(1.3) == []


def test_stamps_never_go_back_and_inactive_unregisters():
    ls = Lockstep(5.0)
    ls.ack('a', 2.0, 0.0, True, 0.0)
    ls.ack('a', 1.0, 0.0, True, 0.0)       # an old ack arriving late must not block again
    assert ls.blocking(2.0) == []
    ls.ack('a', 0.0, 0.0, False, 0.0)
    assert ls.consumers() == {}


@pytest.mark.parametrize('stamp,lag', [(float('nan'), 0.1), (1.0, float('inf')), (1.0, -0.1)])
def test_invalid_acks_are_rejected_with_a_message(stamp, lag):
    ls = Lockstep(5.0)
    assert 'invalid' in ls.ack('x', stamp, lag, True, 0.0)
    assert ls.consumers() == {}


def test_expire_drops_only_silent_blocking_consumers():
    ls = Lockstep(2.0)
    ls.ack('slow', 1.0, 0.0, True, now_real=0.0)
    ls.ack('fresh', 1.0, 0.0, True, now_real=9.0)
    assert ls.expire(5.0, now_real=10.0) == ['slow']
    assert list(ls.consumers()) == ['fresh']


def test_wait_returns_when_another_thread_acks():
    ls = Lockstep(5.0)
    ls.ack('c', 0.0, 0.0, True, 0.0)
    threading.Timer(0.05, lambda: ls.ack('c', 1.0, 0.0, True, 0.1)).start()
    t0 = time.monotonic()
    assert ls.wait(1.0, real_timeout=5.0) == []
    assert time.monotonic() - t0 < 4.0


def test_bad_timeout_refused():
    with pytest.raises(ValueError):
        Lockstep(0.0)
