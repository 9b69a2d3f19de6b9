# One topic of a RelayStatistics message.  Counters since the relay node started.
string topic                  # relative to the UAV namespace, e.g. mission/heartbeat
string type
uint64 sent                   # messages sent (each goes to every peer)
uint64 received               # messages received from all peers and delivered
uint64 dropped                # rate-limited, queue overflow, type / md5 mismatch
uint64 bytes_sent             # packet bytes
uint64 bytes_received
float64 bandwidth_out         # [bytes/s] over the last statistics period
float64 bandwidth_in          # [bytes/s]
