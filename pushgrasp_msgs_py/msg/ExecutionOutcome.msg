# The outcome of one executed push-grasp in the simulated robot (`pushgrasp sim`).

std_msgs/Header header

# True when the goal ended 5 cm or more above the table, between the fingers.
bool success

# Why not: "success", "not captured", "dropped on lift", "obstacle moved",
# "arm hit something", "tracking error", or "rejected: ..." for a trajectory
# the simulator would not run (wrong joints, empty, no lift possible).
string reason

# The goal object's id (the detections' id of the object the trajectory grasped,
# judged as the object nearest the closed hand).
string goal_id

# Every object's final pose in the header frame, in the order of object_ids.
string[] object_ids
geometry_msgs/Pose[] final_poses

# How far (m) the goal rose, the most an obstacle moved, and the largest arm
# joint tracking error (rad) over the execution.
float64 goal_rise
float64 obstacle_moved
float64 max_tracking_error
