# relay/statistics: traffic and drops of one relay node (counters since start).
Header header
string uav_name
float64 period                # [s] the bandwidth figures average over
RelayTopicStatistics[] topics
float64 bandwidth_out         # [bytes/s] all packets (data, keep-alives, to every peer)
float64 bandwidth_in          # [bytes/s]
uint64 bytes_out
uint64 bytes_in
string[] drop_reasons         # parallel to drop_counts: mac, replay, stale, oversize, short,
uint64[] drop_counts          #   magic, malformed, echo, md5_mismatch, rate_limited, ...
string[] peers
bool[] peers_connected        # the outgoing TCP link is up
float64[] peers_age           # [s] since the last authentic packet, -1 = never
