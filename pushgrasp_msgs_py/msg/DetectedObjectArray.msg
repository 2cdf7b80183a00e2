# A set of detected objects: the latest set replaces the previous one.
# header.frame_id: the frame of every pose (the planner's world/table frame);
# header.stamp: when the objects were seen (sets older than the node's
# detection_timeout are ignored).
std_msgs/Header header
DetectedObject[] objects
