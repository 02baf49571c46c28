// What the analysis tools need to know about an arm, as a small interface.
//
// The workspace sampler, the circle and square studies, the figures and the reports work on
// any arm through these two classes; each arm implements them once by calling its own core
// kinematics (worm3dof_arm.hpp for the worm-drive arm). Nothing here computes kinematics.
//
// Units are SI: metres, radians, N, N m. A joint or drive axis is revolute (rad, rad/s, N m) or
// prismatic (m, m/s, N), as its `revolute` flag says.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "tendril/math/vec.hpp"
#include "tendril/motion/cartesian_trajectory.hpp"

namespace tendril::host::analysis {

using Point = Vec3<double>;               // m (or m/s, N: a Cartesian vector)
using JointVector = std::vector<double>;  // one value per joint of Arm::joints()

struct Interval {
  double min;
  double max;
};

// ---------------------------------------------------------------------------------------------
// Workspace: what the Monte Carlo sampler evaluates (workspace.hpp).

// One evaluated sample of the sampled box.
struct WorkspaceSample {
  double x_m, y_m, z_m;  // endpoint in the base frame
  // Density of the map from the sampled box to the workspace: |det dp/dq| (m^3 per unit of the
  // box's measure), so that volume = |box| * E[volume_weight] when the map is one-to-one.
  double volume_weight;
  // The sample's coordinates in the arm's vertical section (e.g. signed radius and height), and
  // the density of the map onto that section, scaled so that area = |box| * E[section_weight].
  double section_u_m, section_v_m;
  double section_weight;
  bool valid;  // false: no configuration exists for these coordinates (e.g. an open linkage)
};

// Where an arm's horizontal reach is measured from: the vertical axis of the base frame (a
// turning base: the reach is sqrt(x^2 + y^2)), or the base frame's x axis, along which a rail
// runs (the reach is the horizontal distance from the rail's line, |y|).
enum class ReachFrom { BaseAxis, RailLine };

// The map from a box of independent joint coordinates, sampled uniformly, to the workspace.
class WorkspaceModel {
 public:
  virtual ~WorkspaceModel() = default;

  // The sampled coordinates (rad or m): the independent joints and their ranges.
  virtual std::vector<Interval> sample_box() const = 0;
  // Names of the sampled coordinates, for output ("theta1", ...).
  virtual std::vector<std::string> sample_names() const = 0;
  // Whether sampled coordinate i is a length (m, shown in mm) rather than an angle (rad, shown
  // in deg). Every coordinate is an angle unless an arm says otherwise.
  virtual bool sample_is_length(std::size_t) const { return false; }

  // Evaluates `n` samples: `q` holds n rows of sample_box().size() coordinates. Called from
  // several threads at once; must not modify shared state.
  virtual void evaluate(const double* q, std::size_t n, WorkspaceSample* out) const = 0;

  // Whether volume_weight is the Jacobian density of a one-to-one map (each workspace point
  // reached by one sampled configuration), which makes |box| * E[w] the volume exactly.
  virtual bool has_volume_density() const = 0;
  // Whether the samples carry section coordinates, and whether section_weight is a density.
  virtual bool has_section() const = 0;
  virtual bool has_section_density() const = 0;
  // What the section coordinates are ("R_mm", "z_mm" and a sentence).
  virtual std::string section_u_name() const = 0;
  virtual std::string section_v_name() const = 0;
  virtual std::string section_description() const = 0;

  // How the largest horizontal reach is measured for this arm.
  virtual ReachFrom reach_from() const { return ReachFrom::BaseAxis; }

  // Hit or miss (docs/analysis.md): an arm that can decide whether a point is reachable (by its
  // inverse kinematics) gets volume and section estimates from points drawn uniformly in a box
  // that holds the whole workspace, the fraction reached times the box.
  virtual bool has_membership() const { return false; }
  // Whether some configuration within every limit puts the endpoint at p (m). Called from
  // several threads at once; must not modify shared state.
  virtual bool contains(const Point&) const { return false; }
  // A box (x, y, z; m) certain to hold the whole workspace.
  virtual std::vector<Interval> bounding_box() const { return {}; }
  // A rectangle (u, v; m) certain to hold the whole section, and the point of the base frame
  // at section coordinates (u, v).
  virtual std::vector<Interval> section_box() const { return {}; }
  virtual Point section_point(double u_m, double v_m) const { return Point{{u_m, 0, v_m}}; }
};

// ---------------------------------------------------------------------------------------------
// The arm: joints, drives, kinematics, statics and the core's own trajectory check.

struct JointInfo {
  std::string name;   // "theta1"
  std::string label;  // "theta1 (J1, base)": for messages and tables
  bool revolute;      // rad; otherwise m
  Interval range;     // rad or m
  bool actuated;      // false: set by the mechanism (worm3dof's theta4)
};

struct DriveInfo {
  std::string id;     // "A1": for column names
  std::string name;   // "A1 (base)"
  bool revolute;      // rad/s and N m; otherwise m/s and N
  double max_speed;   // the motor's limit at this axis
  double max_effort;  // the largest continuous torque (or force) at this axis
};

// A joint outside its range.
struct LimitBreach {
  std::size_t joint;  // 0-based index into Arm::joints()
  double value;       // rad or m
  double bound;       // the end of the range it passes
};

struct IkAnswer {
  bool reached = false;  // some link configuration puts the endpoint at the target
  JointVector q;         // every joint, when reached: inside the ranges if possible, otherwise
                         // the geometric solution nearest to them, never clipped
  std::vector<LimitBreach> breaches;  // every joint of q outside its range
  std::string why;                    // when not reached: one sentence
};

// Cartesian trajectories as the core plans them (a line, a circle or a polyline, timed).
using StudyTrajectory = motion::CartesianTrajectory<double, 8>;
using StudyPath = motion::Path<double, 8>;

// The core's verdict on a trajectory, before any arm would move.
struct CoreVerdict {
  bool accepted;
  std::string sentence;  // why it was refused, or how close to a limit it came
};

class Arm {
 public:
  virtual ~Arm() = default;

  virtual const std::string& name() const = 0;
  virtual const std::vector<JointInfo>& joints() const = 0;
  virtual const std::vector<DriveInfo>& drives() const = 0;
  // The calibration posture the figures draw the arm in.
  virtual JointVector canonical() const = 0;
  virtual const WorkspaceModel& workspace() const = 0;

  // Joint origins from the base to the endpoint (m), for drawing the arm; back() is the endpoint.
  virtual std::vector<Point> skeleton(const JointVector& q) const = 0;

  // Joints that put the endpoint at p (m). `previous` (may be null) is the last solution on a
  // path, so that undetermined joints stay continuous.
  virtual IkAnswer inverse(const Point& p_m, const JointVector* previous) const = 0;

  // Joint rates for the endpoint velocity v (m/s) with everything else the arm holds fixed held
  // fixed (J^-1); nullopt at a singular posture.
  virtual std::optional<JointVector> joint_rates(const JointVector& q,
                                                 const Point& v_m_s) const = 0;
  // Drive-axis rates for joint rates qd: what the motors turn.
  virtual std::vector<double> drive_rates(const JointVector& q, const JointVector& qd) const = 0;

  // Joint torques (or forces) with which the arm exerts the force f (N) at the endpoint (J^T f).
  virtual JointVector joint_efforts(const JointVector& q, const Point& f_n) const = 0;
  // The torques (or forces) the drive axes carry for the joint torques tau.
  virtual std::vector<double> drive_efforts(const JointVector& q, const JointVector& tau) const = 0;

  // Path acceleration and jerk (m/s^2, m/s^3) the arm's planners use, with the given speed.
  virtual motion::PathLimits<double> path_limits(double speed_m_s) const = 0;

  // The core's check of a trajectory against reach, ranges and drive limits.
  virtual CoreVerdict check_trajectory(const StudyTrajectory& trajectory) const = 0;
};

}  // namespace tendril::host::analysis
