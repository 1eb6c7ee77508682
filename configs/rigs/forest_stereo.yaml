# The simulated vehicle's forward-looking stereo rig (sim.forest renders it and publishes
# it: intrinsics with every image, the mounts on /tf_static). Body frame S: x forward,
# y left, z up, at the IMU. Change the camera here and nowhere else.
name: forest_stereo
stereo:
  width: 320                    # [px]
  height: 240                   # [px]
  focal_px: 190                 # fx = fy, principal point at the image centre
  baseline_m: 0.095             # camera 2 to the right of camera 1
  rate_hz: 15
  mount:                        # camera 1 (left) in S
    position_m: [0.10, 0.0475, 0.0]
    rpy_deg: [0, 0, 0]          # looking along S's x; pitch > 0 looks down
imu:                            # at S's origin, S's axes (like EuRoC's ADIS16448)
  rate_hz: 200
  gyro_noise_density: 1.6968e-4   # [rad/s/√Hz]
  gyro_random_walk: 1.9393e-5     # [rad/s²/√Hz]
  accel_noise_density: 2.0e-3     # [m/s²/√Hz]
  accel_random_walk: 3.0e-3       # [m/s³/√Hz]
body:
  radius_m: 0.25                # the collision sphere around S's origin
