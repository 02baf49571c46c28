# Worm-drive 3-DOF revolute arm with a double parallelogram (the end link stays horizontal).
#
# The single source of this arm's geometry, joint ranges and drive train. Host programs read
# this file (it is compiled into `tendril` as the built-in model); the portable core carries
# the same numbers in SI units in core/include/tendril/arms/worm3dof_model.hpp for targets
# without a file system, and a test proves the two equal. Change both together.
#
# Units are in the key names: mm, deg, rpm, N m, V, A. Section numbers refer to the paper
# "worm-drive-3dof-arm" the arm comes from.
name: worm3dof
description: 3-DOF worm-gear revolute arm, double parallelogram, Arduino Mega + 2x L298N

links:                 # classic DH, Table 1 (alpha1 corrected to 90 deg, see docs/kinematics.md)
  l1_mm: 300           # base plane to shoulder axis J2 (d1)
  l2_mm: 300           # upper arm J2-J3 (a2)
  l3_mm: 300           # forearm J3-J4 (a3)
  l4_mm: 175           # end link J4-endpoint (a4), held at theta_end

end_angle_deg: 0       # theta_end = theta2 + theta3 + theta4, fixed by the parallelogram

joints:                # Table 1; theta4's range is derived from theta_end and these
  - name: J1
    min_deg: -45       # base rotation, limited by the wiring (section 4.4)
    max_deg: 45
  - name: J2
    min_deg: 35        # shoulder, limited by the orientation mechanism
    max_deg: 145
  - name: J3
    min_deg: -145      # elbow
    max_deg: -35

canonical_deg: [0, 90, -90]   # calibration posture (Fig. 8): encoders are reset here

drive:                 # section 2.5
  supply_v: 24
  max_current_a: 1.0
  gearmotor_no_load_rpm: 28       # at the worm gearbox's output shaft
  gearmotor_rated_torque_nm: 5    # operating torque at the gearbox's output shaft
  worm_ratio: 280                 # not back-drivable
  motor_pulley_teeth: 24          # HTD 5M, on the gearbox shaft
  joint_pulley_teeth: 40          # HTD 5M, on the joint axis
  encoder_pulses_per_motor_rev: 11  # Hall sensor on the motor shaft, per channel
  encoder_edges_per_pulse: 4      # quadrature: both edges of both channels

motion:                # planner limits; the paper gives only the motors' speed (section 2.5)
  axis_accel_deg_s2: 600       # drive-axis acceleration: 1.76 rad/s reached in 0.17 s
  axis_jerk_deg_s3: 6000       # drive-axis jerk
  path_accel_mm_s2: 2000       # endpoint acceleration along Cartesian paths
  path_jerk_mm_s3: 20000       # endpoint jerk along Cartesian paths
  reduced_speed_mm_s: 250      # endpoint speed in reduced-speed mode (collaborative work)
