# The paper's forward camera, and the gaze turns the heading (common/avoidance gaze.hpp): a
# sweep of +-1 rad about the course every 4 s while no track is within 6 m, otherwise the nearest
# track (coasting ones first) centred in the camera. The pilots' course is kept in the world frame.
name: active_yaw
active_yaw: true
