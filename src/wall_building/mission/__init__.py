"""The mission: SMACH state machines per UAV (issue 7)."""
