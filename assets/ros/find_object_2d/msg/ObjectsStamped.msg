# Each object is 12 floats: id, width, height and the 3x3 homography (find_object_2d).
std_msgs/Header header
std_msgs/Float32MultiArray objects
