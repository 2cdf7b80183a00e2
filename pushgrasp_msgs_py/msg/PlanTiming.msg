# Wall time of one plan request by stage (s).  The stages add up to total, which is
# the response's planning_time: the whole request, from its arrival to the answer.

# Waiting for (or loading, or computing) the goal's capture regions.
float64 regions
# Drawing the pose samples of every object.
float64 sampling
# Everything else of the search: candidates, capture and clearance checks, sweeps,
# the capture estimate, request checks and message conversion.
float64 search
# Inverse kinematics of push starts (the stage "ik"; the push paths it solves are in push_path).
float64 ik
# RRTConnect approach planning.
float64 approach
# Time parameterization of the trajectory.
float64 timing
# Collision estimates of the candidates' trajectories (fresh draws of the obstacles' poses).
float64 risk
# The push as a smooth path IK, every waypoint clear of the obstacle samples.
float64 push_path
# The hand's volume swept along the push against every obstacle sample and the table.
float64 push_sweep
# The fingers closing to their joint limit checked, and their contacts with the goal found.
float64 close
# The lift with the goal held: path IK, arm, hand and goal checked.
float64 lift
# A rearrangement's moves: a sweep's samples pushed by the hand's side (the mechanics), and a
# pick-and-place's carry, put-down, release and retreat found and checked (the place).
float64 mechanics
float64 place
float64 total
