# mission/plan_progress (latched): a UAV's progress on its brick plan, shared over the relay so
# that the team knows which pattern positions are filled (e.g. to start the ORANGE channel).
Header header
string uav_name
int32 channel                 # the UAV's channel (0..2)
string[] placed               # plan item ids 'c<channel>_l<layer>_s<slot>'
string[] abandoned
string current                # id of the brick being handled, '' when none
uint32 remaining              # pending bricks
