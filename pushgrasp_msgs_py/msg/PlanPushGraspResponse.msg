# The response of srv/PlanPushGrasp as a message: `pushgrasp bag plan` records each
# exchange on plain topics of these types, which every bag tool can read.
# Same fields, in the same order, as the service's response (a test keeps them equal).
uint8 SUCCESS=0
uint8 NO_PLAN=1
uint8 UNKNOWN_OBJECT=2
uint8 NO_DETECTIONS=3
uint8 INVALID_INPUT=4
uint8 TIMEOUT=5
uint8 BUSY=6
# An unexpected error inside the planner (logged with its traceback); not the request's fault.
uint8 INTERNAL_ERROR=7
uint8 status
# Human-readable reason, naming the problem when status is not SUCCESS.
string message
pushgrasp_msgs/PushGrasp push_grasp
# Approach, push and finger closing in one trajectory (arm and hand joints).
trajectory_msgs/JointTrajectory trajectory
# Wall-clock time of the whole request (s), capture regions included; never more
# than time_budget + 0.5 s.
float64 planning_time
# planning_time by stage.
pushgrasp_msgs/PlanTiming timing
# The plan as a sequence of actions, the goal's push-grasp last.  One action: the fields above
# describe it.  More (planner "rearrange"): the fields above describe the last; run every
# action's trajectory in order.
pushgrasp_msgs/PushGraspAction[] actions
# The sequence's success estimate: the product of its actions'.
float64 success_estimate
