# One action of a plan (pushgrasp --planner rearrange): what it moves, how, and where that
# object ends.  A plan's actions run in order, each trajectory from where the previous ended.
uint8 PUSH_GRASP=0
uint8 SWEEP=1
uint8 PICK_AND_PLACE=2
# Push the object into the open hand and leave it there, the open hand rising clear of it.
uint8 PUSH_AWAY=3
uint8 kind
# The object the action moves (the goal for the last, PUSH_GRASP, action).
string object_id
# The hand's motion: the push (a sweep: the push of the hand's side, its direction the sweep's).
pushgrasp_msgs/PushGrasp push_grasp
# Every stage of the action in one trajectory (arm and hand joints).
trajectory_msgs/JointTrajectory trajectory
# The trajectory's stages in order (open, approach, push, close, lift, carry, place, release,
# retreat, sweep), each with its start and end (s from the trajectory's start).
string[] stage_names
float64[] stage_starts
float64[] stage_ends
# The action's estimates; success_estimate = capture_estimate * (1 - collision_estimate).
float64 capture_estimate
float64 collision_estimate
float64 success_estimate
# The moved object's pose distribution afterwards: x, y and yaw (about z) in the pose, their
# covariance in the (x, y, yaw) entries of the 6x6 (rows and columns 0, 1, 5), the rest 0.
# For the goal's push-grasp: where the hand holds it.
geometry_msgs/PoseWithCovariance pose_after
