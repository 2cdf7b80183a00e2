# Wall time of one plan request by stage (s).  The stages add up to total, which is
# the response's planning_time: the whole request, from its arrival to the answer.

# Waiting for (or loading, or computing) the goal's capture regions.
float64 regions
# Drawing the pose samples of every object.
float64 sampling
# Everything else of the search: candidates, capture and clearance checks, sweeps,
# the capture estimate, request checks and message conversion.
float64 search
# Inverse kinematics of push starts and push paths.
float64 ik
# RRTConnect approach planning.
float64 approach
# Time parameterization of the trajectory.
float64 timing
# Collision estimates of the candidates' trajectories (fresh draws of the obstacles' poses).
float64 risk
float64 total
