"""rospy publishers that write to their subscribers in the publishing thread (the world node's).

rospy's default (``queue_size=N``) hands every message to one thread per subscriber connection and
yields the GIL at each hand-over; at the physics rate, with /clock alone going to a dozen
subscribers, that hand-over was ~75 % of the world node's time (profile in docs/simulator.md).
Written directly (rospy's ``queue_size=None``), a message costs one ``sendall`` per subscriber and:

* leaves in publication order across topics: the tf of a stamp is on its way before the world
  state a camera renders that stamp's frame from, so a detector always finds the frame's tf;
* is never dropped (a full rospy queue drops its oldest message, and a renderer that misses a
  world state renders from a later one: no longer repeatable);
* a subscriber that stops reading (a stopped process) eventually blocks the publisher once the
  socket buffer is full: the simulation then waits for it, as it waits for lockstep consumers;
  the world node warns when a publication takes longer than ``~publish_stall_warning``.
"""
import warnings

import rospy


def direct_publisher(topic, data_class, latch=False):
    """A ``rospy.Publisher`` without a send queue (rospy warns about ``queue_size=None``, which
    is chosen here on purpose)."""
    with warnings.catch_warnings():
        warnings.simplefilter('ignore', SyntaxWarning)
        return rospy.Publisher(topic, data_class, queue_size=None, latch=latch)
