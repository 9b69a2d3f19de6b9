# control_manager/diagnostics
Header header
string uav_name
string state              # one of the STATE_* values below
bool flying_normally      # airborne, tracking, no emergency
bool has_goal             # a reference or trajectory is still being tracked
string active_estimator   # GPS, OPTFLOW or BRICK
string active_constraints # name of the active dynamics constraints
Reference reference       # current goal in the active estimator's frame
string STATE_LANDED=LANDED
string STATE_TAKING_OFF=TAKING_OFF
string STATE_FLYING=FLYING
string STATE_LANDING=LANDING
string STATE_ELAND=ELAND
string STATE_CRASHED=CRASHED
