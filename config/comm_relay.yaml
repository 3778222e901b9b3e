# comm_relay_node (issue 24, docs/ros_api.md): the radio between the robot namespaces of a
# simulated team. The communication model itself (comm_range, comm_model, comm_relay,
# coordination, comm_base) is sim_node's (config/sim.yaml, the launch arguments).
base_namespace: base_station   # the base station's inbox is <base_namespace>/<inbox>/robot_j/...
inbox: team                    # deliveries go to <receiver>/<inbox>/robot_j/map and .../coexplore/team_report
alive_timeout: 1.0             # s (sim): a robot whose ground truth is this far behind the team's newest is dead (no node)
