# Module planning: its ROS-free library, nodelet and gtests are added here.
