# The request of srv/PlanPushGrasp as a message: `pushgrasp bag plan` records each
# exchange on plain topics of these types, which every bag tool can read.
# Same fields, in the same order, as the service's request (a test keeps them equal).
# Plan a push-grasp of one detected object.

# Id of the goal object in the latest DetectedObjectArray.
string goal_id
# Start configuration; empty name and position: the latest
# sensor_msgs/JointState received, else the configured home configuration.
sensor_msgs/JointState start_state
# "pushgrasp" (default when empty), "tsr" (the static Uncertainty-TSR baseline) or
# "rearrange" (where clutter blocks the goal, move the blockers first: see actions).
string planner
# Pose samples per object; 0: the configured default.
uint32 samples
# Time budget of the whole request (s), capture regions included; 0: the configured
# default.  Past it the answer is TIMEOUT, naming what was not done.
float64 time_budget
# Objects to plan among, in place of the latest set received on the detections topics:
# an executive that fused several looks sends them here.  Empty objects: the latest set.
# Checked as a received set is (frame, stamp age when stamped, finite values).
pushgrasp_msgs/DetectedObjectArray detections
