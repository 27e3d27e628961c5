"""Reliability tooling: fault injection into the closed loop (faults), the checks a faulted run must
pass (flight_check: no collision with the world's true geometry; sim_time: waiting on a sim clock that
may jump backwards) and the soak run's bookkeeping (soak: memory growth, message drops). ROS-free;
the rospy wiring is in test/rostest/fault_*.py and scripts/soak."""
