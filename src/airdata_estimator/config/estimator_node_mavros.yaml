# ros2 run airdata_estimator estimator_node --ros-args --params-file estimator_node_mavros.yaml
estimator_node:
  ros__parameters:
    profile: mavros
    estimator: mhe
    config: default
    input_delay: 0.2          # GNSS velocity arrives at ~5 Hz through mavros
    max_age: 0.6
    air_density: 1.225
    frame_id: map
    imu_topic: /mavros/imu/data
    attitude_topic: /mavros/imu/data
    attitude_type: imu
    gnss_velocity_topic: /mavros/global_position/raw/gps_vel
    gnss_velocity_frame: enu
    pitot_topic: /mavros/imu/diff_pressure
    altitude_topic: /mavros/global_position/rel_alt
    altitude_type: float64
