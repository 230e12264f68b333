local_costmap:
  local_costmap:
    ros__parameters:
      footprint: "[[0.26, 0.165], [0.26, -0.165], [-0.2485, -0.165], [-0.2485, 0.165]]"
