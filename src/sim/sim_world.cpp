// The world's physics: axes, filter and lines every millisecond step, the
// water and the fires at the camera's rate, faults as scheduled.

#include "firetrack/sim/sim_world.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include "firetrack/geometry/angles.hpp"
#include "frame_drops.hpp"
#include "physics/fire.hpp"
#include "physics/steam_plume.hpp"
#include "physics/water_physics.hpp"
#include "physics/wet_ground.hpp"

namespace firetrack::sim {
namespace {

constexpr double kDeviceStepS = 0.002;
constexpr double kWaterStepS = 0.02;
constexpr double kJetHistoryS = 12.0;
// Less than this share of the full flow is a dribble, not water leaving the
// nozzle as a jet.
constexpr double kFlowingFraction = 0.02;
// The jet's centreline is drawn from points this far apart in time.
constexpr double kTrajectorySampleS = 0.02;

RenderSettings render_settings(const Scenario& scenario) {
  RenderSettings settings;
  settings.size = cv::Size(scenario.camera.width, scenario.camera.height);
  settings.noise_sigma = scenario.camera.noise_sigma;
  settings.seed = scenario.seed;
  settings.light = scenario.light;
  settings.frame_rate_hz = scenario.camera.fps;
  return settings;
}

AxisLimits axis_limits(const Scenario& scenario, int joint, double min_deg, double max_deg) {
  const ScenarioRobot& robot = scenario.robot;
  AxisLimits limits;
  limits.max_speed_dps = robot.max_speed_dps;
  limits.max_acceleration_dps2 = robot.max_acceleration_dps2;
  limits.encoder_resolution_deg = robot.encoder_resolution_deg;
  limits.min_deg = min_deg;
  limits.max_deg = max_deg;
  limits.position_bandwidth_hz = robot.position_bandwidth_hz;
  limits.backlash_deg = robot.backlash_deg;
  limits.stiffness_nm_per_deg = robot.drive_stiffness_nm_per_deg;
  limits.encoder_noise_deg = robot.encoder_noise_deg;
  // Each encoder's noise its own stream, repeatable with the scenario's seed.
  limits.noise_seed = scenario.seed * 0x9E3779B97F4A7C15ULL + static_cast<std::uint64_t>(joint);
  return limits;
}

// Frames arriving corrupted, a different way each frame in turn: torn
// (the lower rows lost to a constant filler, as when a transfer is cut
// short), or with a header that does not fit the buffer or the camera
// (another size, a stride shorter than a row, no pixels, the wrong format).
void corrupt(hal::Frame& frame, cv::Mat& image, std::uint64_t index) {
  constexpr std::uint64_t kWays = 5;
  switch (index % kWays) {
    case 0:
      image.rowRange(image.rows * 2 / 5, image.rows).setTo(cv::Scalar::all(128));
      break;
    case 1:
      frame.width_px /= 2;
      frame.height_px /= 2;
      break;
    case 2:
      frame.stride_bytes /= 2;
      break;
    case 3:
      frame.data = nullptr;
      break;
    default:
      if (frame.format == hal::PixelFormat::grey8) {
        frame.format = hal::PixelFormat::bgr8;  // its rows now a third of what they claim
      } else {
        frame.format = hal::PixelFormat::grey8;
        frame.width_px *= 3;
      }
      break;
  }
}

}  // namespace

geometry::RobotGeometry true_geometry(const Scenario& scenario,
                                      const geometry::RobotGeometry& believed) {
  geometry::RobotGeometry robot = believed;
  robot.height_m = scenario.robot.height_m;
  robot.link_m = scenario.robot.link_m;
  robot.joint1_zero_offset_deg += scenario.robot.theta1_zero_error_deg;
  robot.joint2_zero_offset_deg += scenario.robot.theta2_zero_error_deg;
  robot.camera_mount.roll_deg += scenario.camera.mount_error_deg[0];
  robot.camera_mount.pitch_deg += scenario.camera.mount_error_deg[1];
  robot.camera_mount.yaw_deg += scenario.camera.mount_error_deg[2];
  return robot;
}

// The camera: frames at the scenario's rate, rendered from the world at
// their capture time and delivered after the capture latency.
class SimWorld::Camera final : public hal::Camera {
 public:
  explicit Camera(SimWorld& world)
      : world_(world),
        jitter_random_(world.scenario_.seed ^ kJitterStream),
        drops_(world.scenario_.camera.drop_probability, world.scenario_.camera.drop_burst_frames,
               world.scenario_.seed ^ kDropStream) {}

  hal::CameraResult wait_for_frame(hal::Duration timeout, hal::Frame& frame) override {
    const double period_s = 1.0 / world_.scenario_.camera.fps;
    const double latency_s = world_.scenario_.camera.latency_ms / 1000.0;
    const double deadline_s = world_.now_s_ + hal::seconds(timeout);
    for (;;) {
      const double capture_s = static_cast<double>(next_index_) * period_s;
      const double delivery_s = capture_s + latency_s;
      if (delivery_s > deadline_s) {
        world_.advance_to(deadline_s);
        return hal::CameraResult::timeout;
      }
      // Decided once per frame exposed, in order, whatever else befalls it,
      // so that the same seed loses the same frames.
      if (!lost_decided_) {
        lost_ = drops_.next_lost();
        lost_decided_ = true;
      }
      if (world_.fault_active(FaultKind::camera_stall, capture_s)) {
        next_frame();  // a stalled camera delivers nothing
        continue;
      }
      if (lost_) {
        // Exposed, never delivered: the next frame delivered shows the gap
        // in its sequence number and its stamp.
        next_frame();
        continue;
      }
      if (world_.fault_active(FaultKind::camera_failed, capture_s)) {
        // The device reports an error where the frame was due, as a V4L2
        // driver's dequeue fails once the camera has gone.
        world_.advance_to(std::max(delivery_s, world_.now_s_));
        next_frame();
        error_ = "simulated camera: VIDIOC_DQBUF failed: Input/output error";
        return hal::CameraResult::failed;
      }
      world_.advance_to(capture_s);
      world_.render_frame(next_index_);
      const hal::FilterStatus filter = world_.filter_.status();
      world_.advance_to(std::max(delivery_s, world_.now_s_));
      const cv::Mat& image = world_.frame_;
      frame.data = image.data;
      frame.width_px = image.cols;
      frame.height_px = image.rows;
      frame.stride_bytes = static_cast<int>(image.step);
      frame.format = image.channels() == 1 ? hal::PixelFormat::grey8 : hal::PixelFormat::bgr8;
      frame.captured = world_.stamp(stamp_of(capture_s, delivery_s));
      frame.sequence = next_index_;
      frame.filter = filter.position;
      if (world_.fault_active(FaultKind::frames_corrupted, capture_s)) {
        corrupt(frame, world_.frame_, next_index_);
      }
      next_frame();
      return hal::CameraResult::frame;
    }
  }
  std::string error() const override { return error_; }

 private:
  static constexpr std::uint64_t kJitterStream = 0x7157A3D1ULL;
  static constexpr std::uint64_t kDropStream = 0xD809F5A3ULL;

  void next_frame() {
    ++next_index_;
    lost_decided_ = false;
  }

  // The timestamp a frame exposed at capture_s carries: off by the offset
  // and this frame's jitter, yet never before the previous frame's (the
  // driver's stamps only increase), before the clock's start, or after the
  // frame was delivered.
  double stamp_of(double capture_s, double delivery_s) {
    const ScenarioCamera& camera = world_.scenario_.camera;
    const double jitter_s = std::uniform_real_distribution<double>(-1.0, 1.0)(jitter_random_) *
                            camera.timestamp_jitter_ms / 1000.0;
    const double earliest_s = last_stamp_s_ ? *last_stamp_s_ + 1e-6 : 0.0;
    const double stamp_s = std::clamp(capture_s + camera.timestamp_offset_ms / 1000.0 + jitter_s,
                                      earliest_s, std::max(earliest_s, delivery_s));
    last_stamp_s_ = stamp_s;
    return stamp_s;
  }

  SimWorld& world_;
  std::string error_;
  std::uint64_t next_index_ = 0;
  std::mt19937_64 jitter_random_;
  std::optional<double> last_stamp_s_;
  FrameDrops drops_;
  bool lost_decided_ = false;
  bool lost_ = false;
};

SimWorld::SimWorld(const Scenario& scenario, const geometry::RobotGeometry& believed_robot,
                   const SimWiring& wiring)
    : scenario_(scenario),
      wiring_(wiring),
      true_robot_(true_geometry(scenario, believed_robot)),
      true_camera_(true_robot(scenario, believed_robot), true_lens(scenario.camera)),
      azimuth_(axis_limits(scenario, 1, -180.0, 180.0), 0.0),
      elevation_(axis_limits(scenario, 2, 0.0, 120.0), 30.0),
      filter_(0.3, hal::FilterPosition::visible),
      renderer_(render_settings(scenario), scenario.distractors) {
  water_physics_ =
      std::make_unique<physics::WaterPhysics>(scenario, true_robot_, kTrajectorySampleS);
  for (const ScenarioFire& fire : scenario.fires) {
    fire_physics_.emplace_back(fire);
    fires_.push_back(fire_physics_.back().truth());
  }
  wet_ground_ = std::make_unique<physics::WetGround>(scenario.ground);
  steam_ = std::make_unique<physics::SteamPlume>();
  fault_started_.assign(scenario.faults.size(), false);
  illuminator_.high = !wiring_.illuminator_active_high;  // off until the controller says

  camera_ = std::make_unique<Camera>(*this);
  devices_ = std::make_unique<hal::Devices>(
      hal::Devices{clock_, *camera_, filter_, azimuth_, elevation_, alarm_, estop_, flow_, valve_,
                   pump_, fire_relay_, spraying_relay_, fault_relay_, &illuminator_});
  jet_history_.push_back({0.0, true_joints(), false});
  step_devices(0.0, 0.0);
  step_water(0.0, 0.0);
}

SimWorld::~SimWorld() = default;

geometry::JointAngles SimWorld::true_joints() const {
  return {azimuth_.true_position_deg(), elevation_.true_position_deg()};
}

bool SimWorld::in_safe_state() const {
  return !water_.valve_open && !water_.pump_on && azimuth_.halted() && elevation_.halted();
}

RelayTruth SimWorld::relays() const {
  return {fire_relay_.high == wiring_.relays_active_high,
          spraying_relay_.high == wiring_.relays_active_high,
          fault_relay_.high == wiring_.fault_relay_active_high};
}

bool SimWorld::axes_halted() const { return azimuth_.halted() && elevation_.halted(); }

const ScenarioFault* SimWorld::active_fault(FaultKind kind, double t_s, int axis) const {
  for (const ScenarioFault& fault : scenario_.faults) {
    if (fault.kind != kind || (axis != 0 && fault.axis != axis)) continue;
    if (t_s >= fault.at_s && (!fault.duration_s || t_s < fault.at_s + *fault.duration_s)) {
      return &fault;
    }
  }
  return nullptr;
}

bool SimWorld::fault_active(FaultKind kind, double t_s, int axis) const {
  return active_fault(kind, t_s, axis) != nullptr;
}

void SimWorld::inject(ScenarioFault fault) {
  fault.at_s = now_s_;
  scenario_.faults.push_back(std::move(fault));
  fault_started_.push_back(false);
}

void SimWorld::clear(FaultKind kind) {
  for (ScenarioFault& fault : scenario_.faults) {
    if (fault.kind != kind || now_s_ < fault.at_s) continue;
    if (fault.duration_s && now_s_ >= fault.at_s + *fault.duration_s) continue;  // over already
    fault.duration_s = now_s_ - fault.at_s;
  }
  for (FaultEvent& event : fault_events_) {
    if (event.kind == kind && (!event.end_s || *event.end_s > now_s_)) event.end_s = now_s_;
  }
}

bool SimWorld::alarm_line_active(double t_s) const {
  const bool raised = std::any_of(
      scenario_.alarms.begin(), scenario_.alarms.end(), [t_s](const ScenarioAlarm& alarm) {
        return t_s >= alarm.at_s && (!alarm.clear_s || t_s < *alarm.clear_s);
      });
  const ScenarioFault* chatter = active_fault(FaultKind::alarm_chatter, t_s);
  if (!chatter) return raised;
  // A bouncing contact: the other level first, then back, every toggle_s.
  const auto flips = static_cast<long long>(std::floor((t_s - chatter->at_s) / chatter->toggle_s));
  return flips % 2 == 0 ? !raised : raised;
}

void SimWorld::apply_faults(double t_s) {
  for (std::size_t index = 0; index < scenario_.faults.size(); ++index) {
    const ScenarioFault& fault = scenario_.faults[index];
    if (fault_started_[index] || t_s < fault.at_s) continue;
    // Over before it took effect (a jam cleared before any move): nothing happened.
    if (fault.duration_s && t_s >= fault.at_s + *fault.duration_s) continue;
    if (fault.kind == FaultKind::filter_stuck && !filter_was_requested_) continue;
    fault_started_[index] = true;
    FaultEvent event{fault.kind, t_s, std::nullopt, std::nullopt};
    if (fault.duration_s) event.end_s = fault.at_s + *fault.duration_s;
    if (fault.kind == FaultKind::filter_stuck &&
        filter_.status().position == hal::FilterPosition::moving) {
      event.filter_mid_travel_s = filter_.progress() * filter_.travel_s();
    }
    fault_events_.push_back(event);
  }
  const hal::Timestamp now = stamp(t_s);
  azimuth_.set_communication_lost(fault_active(FaultKind::axis_comm_loss, t_s, 1), now);
  elevation_.set_communication_lost(fault_active(FaultKind::axis_comm_loss, t_s, 2), now);
  azimuth_.set_drive_fault(fault_active(FaultKind::axis_fault, t_s, 1));
  elevation_.set_drive_fault(fault_active(FaultKind::axis_fault, t_s, 2));
  filter_.set_jammed(fault_active(FaultKind::filter_stuck, t_s));
  for (auto [name, output] :
       {std::pair{"valve", &valve_}, std::pair{"pump", &pump_},
        std::pair{"fire_confirmed_relay", &fire_relay_},
        std::pair{"spraying_relay", &spraying_relay_}, std::pair{"fault_relay", &fault_relay_},
        std::pair{"illuminator", &illuminator_}}) {
    // A failed output driver refuses the writes and its line keeps the
    // level it had (a GPIO chip's output latch): a valve open stays open,
    // a pump running runs on, a relay stays as it was (docs/simulator.md).
    output->failing = output_fault_active(name, t_s);
  }
  // The valve's driver stuck energised: the valve opens, the writes succeed.
  if (fault_active(FaultKind::valve_stuck_energised, t_s)) valve_.high = wiring_.valve_active_high;
  water_physics_->supply.set_valve_stuck(fault_active(FaultKind::valve_stuck, t_s));
}

bool SimWorld::output_fault_active(std::string_view output, double t_s) const {
  for (const ScenarioFault& fault : scenario_.faults) {
    if (fault.kind != FaultKind::output_failed || fault.output != output) continue;
    if (t_s >= fault.at_s && (!fault.duration_s || t_s < fault.at_s + *fault.duration_s)) {
      return true;
    }
  }
  return false;
}

void SimWorld::advance_to(double t_s) {
  while (now_s_ + 1e-12 < t_s) {
    const double dt_s = std::min(kDeviceStepS, t_s - now_s_);
    now_s_ += dt_s;
    step_devices(now_s_, dt_s);
    if (now_s_ + 1e-12 >= next_water_s_) {
      step_water(now_s_, kWaterStepS);
      next_water_s_ += kWaterStepS;
    }
  }
  clock_.set(stamp(now_s_));
}

void SimWorld::step_fires(double t_s, double dt_s) {
  rendered_fires_.clear();
  const physics::WaterFootprint footprint = physics::footprint_of(water_);
  for (std::size_t index = 0; index < fire_physics_.size(); ++index) {
    physics::Fire& fire = fire_physics_[index];
    fire.step(t_s, dt_s, footprint);
    fires_[index] = fire.truth();
    if (auto rendered = fire.rendered(static_cast<std::uint32_t>(index))) {
      rendered->wind_mps = water_.wind_mps;
      rendered_fires_.push_back(*rendered);
    }
  }
  wet_ground_->add(footprint, t_s, dt_s);
  steam_->step(dt_s, fires_, water_.wind_mps);
}

double SimWorld::ground_water_mm(const Eigen::Vector2d& point_m) const {
  return wet_ground_->water_mm(point_m, now_s_);
}

const std::vector<RenderedSteamPuff>& SimWorld::steam() const { return steam_->puffs(); }

void SimWorld::step_devices(double t_s, double dt_s) {
  const hal::Timestamp now = stamp(t_s);
  clock_.set(now);
  // A jam shows at the first move it stops: remember that a move was asked
  // (or is under way: jammed mid-travel, the filter stays between positions).
  filter_was_requested_ = filter_.status().requested != filter_.status().position;
  apply_faults(t_s);
  // The jet's reaction on the joints while water leaves the nozzle.
  const double reaction_mpa = water_.flowing ? water_.pressure_mpa : 0.0;
  azimuth_.set_load_torque(scenario_.robot.joint1_reaction_torque_nm_per_mpa * reaction_mpa);
  elevation_.set_load_torque(scenario_.robot.joint2_reaction_torque_nm_per_mpa * reaction_mpa);
  azimuth_.advance(now, dt_s);
  elevation_.advance(now, dt_s);
  filter_.advance(now);

  alarm_.reading.high = alarm_line_active(t_s) == wiring_.alarm_active_high;
  const bool estop = fault_active(FaultKind::estop, t_s);
  estop_.reading.high = estop == wiring_.estop_active_high;

  water_.valve_open = valve_.high == wiring_.valve_active_high;
  water_.pump_on = pump_.high == wiring_.pump_active_high;
  physics::WaterSupply& supply = water_physics_->supply;
  supply.step(t_s, dt_s, water_.pump_on, water_.valve_open,
              !fault_active(FaultKind::flow_lost, t_s));
  water_.valve_opening = supply.valve_opening();
  water_.pressure_mpa = supply.nozzle_pressure_mpa();
  water_.flow_fraction = supply.flow_fraction();
  water_.flowing = water_.flow_fraction >= kFlowingFraction;
  water_.flow_switch = supply.flow_switch_closed();
  flow_.reading.high = water_.flow_switch == wiring_.flow_active_high;

  if (!in_safe_state()) {
    safe_since_s_.reset();
  } else if (!safe_since_s_) {
    safe_since_s_ = t_s;
  }
  const JointSpeeds speeds = true_joint_speeds();
  if (std::abs(speeds.theta1_dps) >= kStillDps || std::abs(speeds.theta2_dps) >= kStillDps) {
    axes_still_since_s_.reset();
  } else if (!axes_still_since_s_) {
    axes_still_since_s_ = t_s;
  }

  jet_history_.push_back({t_s, true_joints(), water_.flowing});
  while (jet_history_.size() > 2 && jet_history_.front().t_s < t_s - kJetHistoryS) {
    jet_history_.pop_front();
  }
}

}  // namespace firetrack::sim
