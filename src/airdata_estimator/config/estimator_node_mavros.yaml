# ros2 run airdata_estimator estimator_node --ros-args --params-file estimator_node_mavros.yaml
estimator_node:
  ros__parameters:
    profile: mavros
    estimator: mhe
    config: real              # a real aircraft's sensors (README "Realistic sensors"; on ALFA 0.82 / 0.84 m/s from ArduPilot's wind against default's 1.03 / 1.22)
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
