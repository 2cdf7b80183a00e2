# A planned push-grasp (Dogar & Srinivasa 2010).

# Unit push direction in the plane of the table, in hand_start's frame.
geometry_msgs/Vector3 direction
# Push distance (m); 0 is a plain static grasp.
float64 distance
# Hand aperture during the push (m, fingertip to fingertip).
float64 aperture
# Lateral offset of the hand from the goal object's mean position (m).
float64 lateral_offset
# Tool frame (palm centre) at the start of the push.
geometry_msgs/PoseStamped hand_start
# Fraction of fresh pose samples of the goal object this push captures
# (an estimate of the success probability, 0..1).
float64 capture_estimate
# Fraction of fresh joint draws of the other objects' poses in which the robot,
# anywhere along the trajectory (approach, push, close), touches one of them
# (1 when it touches the table); the hand touching the goal does not count.
float64 collision_estimate
# Fraction of fresh goal poses that overlap the hand at its start pose.
float64 start_overlap
