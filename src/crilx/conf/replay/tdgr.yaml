# Trajectory DGR: whole generated state trajectories (video generator) labelled by the previous policy.
name: tdgr
