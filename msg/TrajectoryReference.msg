# A time-parametrised reference (paper Eq. 1): point k is to be reached at time k*dt after the
# trajectory is accepted.  dt [s] > 0.
Header header
float64 dt
Reference[] points
