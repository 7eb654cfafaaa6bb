#include "firetrack/campaign/distributions.hpp"

#include <sstream>
#include <utility>

#include "firetrack/config/read_keys.hpp"

namespace firetrack::campaign {
namespace {

using config::NumberRange;

// The scenario reader's bounds on what these distributions set
// (src/sim/scenario), so that every draw makes a scenario it accepts.
constexpr double kMinPressureMpa = 0.05;
constexpr double kMaxPressureMpa = 5.0;
constexpr double kMinDragScale = 0.05;
constexpr double kMaxDragScale = 10.0;
constexpr double kMaxMisalignmentDeg = 5.0;

const std::string kDocFile = "docs/simulator.md";

std::string format(double value) { return NumberRange::format(value); }

// A distribution as a key: `[low, high]`, each within `range`.
template <typename Struct>
config::Key<Struct> uniform(std::string key, Uniform Struct::*member, NumberRange range,
                            std::string unit, std::string doc) {
  return config::numbers<Struct>(
      std::move(key),
      [member](const Struct& value) {
        return std::vector<double>{(value.*member).low, (value.*member).high};
      },
      [member](Struct& value, const std::vector<double>& read) {
        if (read.size() == 2) value.*member = {read[0], read[1]};
      },
      2, range, std::move(unit), std::move(doc));
}

const config::Keys<TrialSettings>& trial_keys() {
  using T = TrialSettings;
  static const config::Keys<T> keys{
      config::number("duration_s", &T::duration_s, NumberRange::between(10.0, 3600.0), "s",
                     "each trial's incident, simulated time"),
      config::number("alarm_at_s", &T::alarm_at_s, NumberRange::between(0.0, 60.0), "s",
                     "when the alarm comes, from the trial's start"),
      config::number("flow_l_per_s", &T::flow_l_per_s, NumberRange::positive(500.0), "L/s",
                     "the monitor's flow, for the litres of water off target (the world has no "
                     "flow rate yet)"),
  };
  return keys;
}

const config::Keys<FireDistributions>& fire_keys() {
  using F = FireDistributions;
  static const config::Keys<F> keys{
      config::number("reach_share", &F::reach_share, NumberRange::positive(1.0), "",
                     "the fire lies within this share of the world's jet's reach in its "
                     "direction"),
      uniform("diameter_m", &F::diameter_m, NumberRange::between(0.05, 20.0), "m",
              "the burning area's diameter"),
  };
  return keys;
}

const config::Keys<WindDistributions>& wind_keys() {
  using W = WindDistributions;
  static const config::Keys<W> keys{
      uniform("speed_mps", &W::speed_mps, NumberRange::between(0.0, 30.0), "m/s",
              "the mean wind's speed"),
      uniform("direction_deg", &W::direction_deg, NumberRange::between(-360.0, 720.0), "deg",
              "where it blows to, counter-clockwise from the ground's x axis"),
      uniform("turbulence_intensity", &W::turbulence_intensity, NumberRange::between(0.0, 2.0), "",
              "each gust component's standard deviation over the mean wind's speed"),
      uniform("calm_gust_mps", &W::calm_gust_mps, NumberRange::between(0.0, 15.0), "m/s",
              "the gusts' least standard deviation, each component: in light air"),
      uniform("gust_period_s", &W::gust_period_s, NumberRange::positive(600.0), "s",
              "the gusts' time scale (their correlation time)"),
  };
  return keys;
}

const config::Keys<JetDistributions>& jet_keys() {
  using J = JetDistributions;
  static const config::Keys<J> keys{
      uniform("drag_factor", &J::drag_factor, NumberRange::between(0.0, 20.0), "",
              "a factor on the world's jet's droplet drag ([water] drag_scale)"),
      uniform("velocity_coefficient", &J::velocity_coefficient, NumberRange::positive(1.0), "",
              "the real nozzle's exit speed over Bernoulli's ideal"),
      uniform("pressure_factor", &J::pressure_factor, NumberRange::positive(10.0), "",
              "the real pressure over the configuration's [jet] pressure_mpa"),
      uniform("misalignment_deg", &J::misalignment_deg, NumberRange::between(0.0, 10.0), "deg",
              "the jet leaving off the nozzle's axis by this much"),
      uniform("misalignment_direction_deg", &J::misalignment_direction_deg,
              NumberRange::between(-360.0, 720.0), "deg",
              "and in this direction about the axis (0 right, 90 up)"),
      uniform("valve_stroke_s", &J::valve_stroke_s, NumberRange::between(0.0, 30.0), "s",
              "the valve's time from closed to open"),
  };
  return keys;
}

const config::Keys<InstallationDistributions>& installation_keys() {
  using I = InstallationDistributions;
  static const config::Keys<I> keys{
      uniform("joint_zero_error_deg", &I::joint_zero_error_deg, NumberRange::between(-10.0, 10.0),
              "deg", "each joint's zero against the controller's belief"),
      uniform("mount_error_deg", &I::mount_error_deg, NumberRange::between(-10.0, 10.0), "deg",
              "the camera's mounting against the belief: each of roll, pitch and yaw"),
      uniform("backlash_deg", &I::backlash_deg, NumberRange::between(0.0, 5.0), "deg",
              "each joint's backlash"),
  };
  return keys;
}

const config::Keys<CameraDistributions>& camera_keys() {
  using C = CameraDistributions;
  static const config::Keys<C> keys{
      uniform("latency_ms", &C::latency_ms, NumberRange::between(0.0, 1000.0), "ms",
              "capture to delivery"),
      uniform("distortion_k1", &C::distortion_k1, NumberRange::between(-1.0, 1.0), "",
              "the lens's distortion the calibration left: k1"),
      uniform("distortion_k2", &C::distortion_k2, NumberRange::between(-1.0, 1.0), "", "k2"),
      uniform("distortion_p", &C::distortion_p, NumberRange::between(-0.1, 0.1), "",
              "each of p1 and p2"),
  };
  return keys;
}

const config::Tables<Distributions>& tables() {
  using D = Distributions;
  static const config::Tables<D> all{
      config::table<D>("trial", kDocFile, trial_keys(), &D::trial),
      config::table<D>("fire", kDocFile, fire_keys(), &D::fire),
      config::table<D>("wind", kDocFile, wind_keys(), &D::wind),
      config::table<D>("jet", kDocFile, jet_keys(), &D::jet),
      config::table<D>("installation", kDocFile, installation_keys(), &D::installation),
      config::table<D>("camera", kDocFile, camera_keys(), &D::camera),
  };
  return all;
}

// Every distribution's low above its high, at its key.
std::vector<config::KeyProblem> inverted_ranges(const Distributions& distributions) {
  std::vector<config::KeyProblem> problems;
  for (const config::Table<Distributions>& table : tables()) {
    for (const config::Key<Distributions>& key : table.keys) {
      if (key.info.kind != config::KeyKind::numbers) continue;
      const std::optional<config::KeyValue> value = key.get(distributions);
      const auto* pair = value ? std::get_if<std::vector<double>>(&*value) : nullptr;
      if (pair && pair->size() == 2 && (*pair)[0] > (*pair)[1]) {
        problems.push_back({table.path + "." + key.info.key,
                            "the low end " + format((*pair)[0]) + " is above the high end " +
                                format((*pair)[1]) + " (give [low, high])"});
      }
    }
  }
  return problems;
}

Distributions read_root(config::TableReader& root) {
  Distributions distributions;
  config::OpenedTables opened(root);
  config::read_tables(opened, tables(), distributions);
  opened.reject_unknown_keys();
  config::report_problems(root, inverted_ranges(distributions));
  return distributions;
}

}  // namespace

Distributions load_distributions(const std::filesystem::path& path) {
  config::TomlDocument document = config::TomlDocument::load(path);
  Distributions distributions = config::read_document(document, read_root);
  distributions.source = path.string();
  return distributions;
}

Distributions parse_distributions(std::string_view toml_text, std::string source_name) {
  config::TomlDocument document = config::TomlDocument::parse(toml_text, source_name);
  Distributions distributions = config::read_document(document, read_root);
  distributions.source = std::move(source_name);
  return distributions;
}

std::vector<config::KeyProblem> check_against_model(const Distributions& distributions,
                                                    const geometry::JetParameters& model) {
  std::vector<config::KeyProblem> problems;
  const Uniform& pressure = distributions.jet.pressure_factor;
  if (pressure.low * model.pressure_mpa < kMinPressureMpa ||
      pressure.high * model.pressure_mpa > kMaxPressureMpa) {
    problems.push_back({"jet.pressure_factor",
                        "times the configured " + format(model.pressure_mpa) + " MPa gives " +
                            format(pressure.low * model.pressure_mpa) + " to " +
                            format(pressure.high * model.pressure_mpa) + " MPa; the world takes " +
                            format(kMinPressureMpa) + " to " + format(kMaxPressureMpa) + " MPa"});
  }
  const Uniform& drag = distributions.jet.drag_factor;
  if (drag.low < kMinDragScale || drag.high > kMaxDragScale) {
    problems.push_back({"jet.drag_factor", "gives [water] drag_scale " + format(drag.low) + " to " +
                                               format(drag.high) + "; the world takes " +
                                               format(kMinDragScale) + " to " +
                                               format(kMaxDragScale)});
  }
  const Uniform& misalignment = distributions.jet.misalignment_deg;
  if (misalignment.high > kMaxMisalignmentDeg) {
    problems.push_back({"jet.misalignment_deg", "up to " + format(misalignment.high) +
                                                    " deg; the world takes at most " +
                                                    format(kMaxMisalignmentDeg) + " deg"});
  }
  return problems;
}

std::vector<config::SectionInfo> distributions_sections(const Distributions& values) {
  return config::describe_tables(tables(), values);
}

}  // namespace firetrack::campaign
