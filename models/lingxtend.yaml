# LingXtend: a 6-DOF hybrid arm. Two sliders run independently on one rail; two links join them
# to a platform that a 1:1 meshed-gear pair keeps parallel to the rail (moving the sliders apart
# lowers it: "the split"); four serial revolute joints stand on the platform.
#
# The single source of this arm's geometry and limits. Host programs read this file (it is
# compiled into `tendril` as the built-in model); the portable core carries the same numbers in
# SI units in core/include/tendril/arms/lingxtend_model.hpp, and a test proves the two equal.
# Change both together.
#
# Units are in the key names: mm, deg. The paper gives the rail length and d1..d4; it leaves the
# offsets e1..e4 and h without values and gives no limits. Those below are chosen to meet the
# geometry the paper reports; docs/kinematics.md explains each choice.
name: lingxtend
description: 6-DOF hybrid arm, single-rail dual-slider meshed-gear parallel linkage + 4 revolute

rail:                    # frame A at the start of the rail: x along it, z up
  length_mm: 1212        # Table III, section III.B
  slider_length_mm: 196  # e3: carriage length; the link pivots at its middle
  min_gap_mm: 20         # closest approach of the carriages (b >= 20); with e3 this leaves
                         # slider 1 the paper's 0..800 mm of travel: 1212 - 2 x 196 - 20 = 800

linkage:
  link_mm: 393               # d1 (section III.B)
  gear_distance_mm: 60       # e2: centre distance of the meshed 1:1 gears (the links' top pivots)
  pivot_height_mm: 50        # h: slider pivots above A
  apex_height_mm: 40         # e1: C (the serial part's base) above the gear centres
  apex_lateral_mm: 151       # e4: C's offset from A across the rail (eq. 3); sets the maximum
                             # horizontal working radius 151 + 160 + 145 + 118 = 574 mm
  min_link_elevation_deg: 17.2  # margin from the straight pose; sets the split's vertical
                                # range to 269 mm (Fig. 10a)

serial:                  # Table I read as modified DH; theta3 measured from the horizontal
  d2_mm: 160             # joint 1 (theta1, vertical axis) to joint 2 (theta2, vertical axis)
  d3_mm: 145             # joint 2 to the pitch axis (theta3)
  d4_mm: 118             # pitch axis to the tool tip, along the roll axis (theta4)

joints:                  # the paper's joints 3..6; ranges are ours (the paper gives none)
  - name: theta1
    min_deg: -170        # yaw of link d2 about C, from the rail's direction
    max_deg: 170
  - name: theta2
    min_deg: -150        # yaw of link d3 relative to d2; the two links cannot fold flat
    max_deg: 150
  - name: theta3
    min_deg: -90         # pitch of the tool axis: straight down to straight up
    max_deg: 90
  - name: theta4
    min_deg: -180        # roll about the tool axis
    max_deg: 180

motion:                  # planner limits (core/include/tendril/arms/lingxtend_trajectory.hpp)
  slider_speed_mm_s: 1500      # Table III, "Speed 1.5 m/s": each slider's top speed on the rail
  slider_accel_mm_s2: 3000     # ours: 1.5 m/s reached in 0.5 s
  slider_jerk_mm_s3: 30000     # ours
  joint_speed_deg_s: 180       # ours, each of theta1..theta4 (the paper gives no joint speed)
  joint_accel_deg_s2: 720      # ours: 180 deg/s reached in 0.25 s
  joint_jerk_deg_s3: 7200      # ours
