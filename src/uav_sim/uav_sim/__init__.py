"""uav_sim: the X8 flying-wing simulator (pure Python core) and its ROS 2 node."""
