# ros2 run airdata_estimator estimator_node --ros-args --params-file estimator_node_uav_sim.yaml
estimator_node:
  ros__parameters:
    profile: uav_sim
    estimator: mhe
    config: default
    use_sim_time: true
    input_delay: 0.1
    max_age: 0.5
    air_density: 1.225
    frame_id: map
