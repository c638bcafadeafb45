# The paper's sensing: one forward camera (the scenario's `camera:` section: the AR.Drone's
# 640x360, 92 deg, 30 Hz), the heading the pilot's. A sensing option (common/trial experiment.hpp):
#   orcamesh_experiments EXPERIMENT.yaml --sensing deploy/scenarios/sensing/paper.yaml
name: paper
