# /sim/lockstep/ack: a consumer that must not fall behind the simulation publishes, after it has
# processed everything up to `stamp`, an ack.  The world does not advance sim time beyond
# stamp + max_lag for any active consumer; active=false unregisters it.
string consumer
time stamp
float64 max_lag           # [s] sim time the consumer may lag behind
bool active
