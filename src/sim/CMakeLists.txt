# Module sim: its ROS-free library, nodelet and gtests are added here.
