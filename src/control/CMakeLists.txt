# Module control: its ROS-free library, nodelet and gtests are added here.
