"""rospy publishers that write to their subscribers in the publishing thread (the world node's).

rospy's default (``queue_size=N``) hands every message to one thread per subscriber connection and
yields the GIL at each hand-over; at the physics rate, with /clock alone going to a dozen
subscribers, that hand-over was ~75 % of the world node's time (profile in docs/simulator.md).
Written directly (rospy's ``queue_size=None``), a message costs one ``sendall`` per subscriber and:

* leaves in publication order across topics: the tf of a stamp is on its way before the world
  state a camera renders that stamp's frame from, so a detector always finds the frame's tf;
* is never dropped (a full rospy queue drops its oldest message, and a renderer that misses a
  world state renders from a later one: no longer repeatable);
* goes out at once: TCP_NODELAY on every subscriber's socket, whatever the subscriber asked for
  (tf2_ros, for one, does not ask: with Nagle's algorithm and delayed ACKs a /tf message could
  wait tens of ms, long after the camera frame of its stamp, and the detector dropped the frame);
* a subscriber that stops reading (a stopped process) eventually blocks the publisher once the
  socket buffer is full: the simulation then waits for it, as it waits for lockstep consumers;
  the world node warns when a publication takes longer than ``~publish_stall_warning``.
"""
import socket
import warnings

import rospy


class _NoDelay(rospy.SubscribeListener):
    """Sets TCP_NODELAY on each new subscriber connection of one publisher (rospy's own
    ``tcp_nodelay`` only applies when the subscriber does not say, and roscpp always says)."""

    def __init__(self):
        self.publisher = None

    def peer_subscribe(self, topic_name, topic_publish, peer_publish):
        for c in list(getattr(getattr(self.publisher, 'impl', None), 'connections', ())):
            sock = getattr(c, 'socket', None)
            if sock is not None:
                try:
                    sock.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
                except OSError:   # closed meanwhile: rospy drops the connection
                    pass


def direct_publisher(topic, data_class, latch=False):
    """A ``rospy.Publisher`` without a send queue (rospy warns about ``queue_size=None``, which
    is chosen here on purpose) and with TCP_NODELAY on every subscriber connection."""
    listener = _NoDelay()
    with warnings.catch_warnings():
        warnings.simplefilter('ignore', SyntaxWarning)
        pub = rospy.Publisher(topic, data_class, subscriber_listener=listener, queue_size=None,
                              latch=latch, tcp_nodelay=True)
    listener.publisher = pub
    return pub
