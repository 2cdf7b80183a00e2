# One object detected on the table by a perception node.

# Unique id of the object within a detection set, e.g. "juice_bottle".
string id

# Shape of the object: an upright prism standing on the table.
uint8 SHAPE_CYLINDER=0
uint8 SHAPE_BOX=1
uint8 shape

# Dimensions in metres.  Cylinder: [radius, height].  Box: [x, y, z] (x, y in
# the object's frame on the table, z its height).
float64[] dimensions

# Pose of the object's centre in the header frame of the array, with the
# 6x6 row-major covariance over (x, y, z, rot x, rot y, rot z) as ROS
# defines it.  The planner uses the (x, y, rot z) block and the yaw of the
# orientation; z is taken from the table.
geometry_msgs/PoseWithCovariance pose
