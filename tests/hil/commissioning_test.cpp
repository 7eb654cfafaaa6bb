// The commissioning procedure of docs/commissioning-shots.md end to end, on
// simulated worlds whose jet is not config/sim.toml's model: the test shots
// config/commissioning-sim.toml configures, fired by the controller in
// maintenance; the shots file it writes, fitted as firetrack-calibrate
// fit-compensation fits it (the same library calls: load, fit, refusals,
// fragments); the fragments pasted over the configuration, what the shots
// taught kept; then incidents at several ranges. Judged by the world's truth
// (where the water fell): the first shot after commissioning lands closer to
// the fire than the first shot before it, at every range tried.

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <ostream>
#include <sstream>
#include <string>
#include <vector>

#include "firetrack/app/calibration/aim_map_store.hpp"
#include "firetrack/app/calibration/shots_fit.hpp"
#include "firetrack/app/config/config.hpp"
#include "firetrack/app/daemon/test_shot_writer.hpp"
#include "firetrack/control/test_shots.hpp"
#include "firetrack/harness/sim_incident.hpp"
#include "firetrack/sim/scenario.hpp"
#include "sim_bench.hpp"

namespace firetrack::app {
namespace {

const std::filesystem::path kSource(FIRETRACK_SOURCE_DIR);
const std::filesystem::path kConfigPath = kSource / "config" / "commissioning-sim.toml";
// The incidents' fires: along the shots' azimuth and off it, near and far.
struct FireAt {
  double azimuth_deg;
  double range_m;
};
const std::vector<FireAt> kFires{{30.0, 22.0}, {30.0, 38.0}, {45.0, 50.0}, {20.0, 61.0}};

std::string read_text(const std::filesystem::path& path) {
  std::ifstream file(path);
  std::stringstream text;
  text << file.rdbuf();
  return text.str();
}

// The configuration text with the section a fragment starts with replaced
// by the fragment, as a person pastes it.
std::string paste(std::string toml, const std::string& fragment) {
  const std::string header = fragment.substr(0, fragment.find('\n') + 1);
  const std::size_t start = toml.find("\n" + header);
  EXPECT_NE(start, std::string::npos) << header;
  if (start == std::string::npos) return toml;
  const std::size_t end = toml.find("\n[", start + 1);
  toml.replace(start + 1, (end == std::string::npos ? toml.size() : end + 1) - (start + 1),
               fragment + "\n");
  return toml;
}

struct World {
  const char* name;
  // The scenario's [water] table: the jet the controller does not know.
  // Empty: the commissioning scenario the configuration names, as it is.
  std::string water;
};

// gtest names the world by its name, not its bytes.
void PrintTo(const World& world, std::ostream* out) { *out << world.name; }

// The scenario file's text without its duration, which the test sets.
std::string scenario_body(const std::filesystem::path& path) {
  std::istringstream lines(read_text(path));
  std::string body;
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("duration_s", 0) != 0) body += line + "\n";
  }
  return body;
}

// The world's water as the scenario has it, with a fire at `fire` and the
// alarm at 1 s.
sim::Scenario incident_world(const World& world, const FireAt& fire) {
  const double azimuth_rad = fire.azimuth_deg * M_PI / 180.0;
  std::ostringstream text;
  // Without gusts: commissioning corrects the aim's own error, which a gust
  // of the moment (0.3 m/s, the default) would add to or take from by
  // tenths of a metre at 61 m, differently for each aim.
  text << "duration_s = 240.0\n"
       << world.water << "[wind]\ngust_mps = 0.0\n"
       << "[alarm]\nat_s = 1.0\n[[fire]]\nx_m = " << fire.range_m * std::cos(azimuth_rad)
       << "\ny_m = " << fire.range_m * std::sin(azimuth_rad) << "\n";
  return sim::parse_scenario(text.str(), std::string("commissioning_test ") + world.name);
}

class HilCommissioning : public ::testing::TestWithParam<World> {};

TEST_P(HilCommissioning, TheFirstShotAfterCommissioningLandsCloserAtEveryRange) {
  World world = GetParam();
  const std::string config_text = read_text(kConfigPath);
  const FiretrackConfig shipped = load_config(kConfigPath);
  ASSERT_TRUE(shipped.control.test_shots.enabled);
  if (world.water.empty()) {
    ASSERT_TRUE(shipped.devices && shipped.devices->sim.scenario);
    const std::filesystem::path scenario = *shipped.devices->sim.scenario;
    ASSERT_EQ(std::filesystem::weakly_canonical(scenario),
              kSource / "scenarios" / "commissioning_shots.toml");
    world.water = scenario_body(scenario);
  }

  // 1. The test shots, in maintenance, as firetrackd --test-shots fires them.
  hil::SimBench bench(shipped,
                      sim::parse_scenario("duration_s = 1200.0\n" + world.water,
                                          std::string("commissioning shots ") + world.name));
  control::Controller& controller = bench.controller();
  controller.request_maintenance(true);
  ASSERT_TRUE(bench.step_until(
      [&] { return controller.state() == control::SupervisorState::maintenance; }, 1.0));
  controller.request_test_shots();
  ASSERT_TRUE(bench.step_until(
      [&] { return controller.test_shots().phase != control::TestShotPhase::running; }, 1000.0));
  const control::TestShotRun& run = controller.test_shots();
  ASSERT_EQ(run.phase, control::TestShotPhase::complete) << run.abort_reason;
  ASSERT_EQ(run.shots.size(), shipped.control.test_shots.elevations_deg.size());

  // 2. The shots file, fitted as fit-compensation fits it: no refusal.
  const std::string shots_text = format_shots_file(run, "commissioning_test");
  const auto shots = calibration::parse_shots(shots_text, "test-shots.toml");
  ASSERT_TRUE(shots.has_value()) << shots.error();
  const auto fit = calibration::fit_shots(*shots, shipped);
  ASSERT_TRUE(fit.has_value()) << fit.error() << "\n" << shots_text;
  EXPECT_TRUE(fit->warnings.empty());
  ASSERT_TRUE(fit->jet) << fit->jet_refusal;
  // The documented shots cover the monitoring radius, two or more per segment.
  EXPECT_LE(fit->coverage.extrapolation_deg, shipped.control.test_shots.max_extrapolation_deg);
  for (const calibration::SegmentCoverage& segment : fit->coverage.segments) {
    EXPECT_GE(segment.shots.size(), 2u) << segment.from_deg;
  }
  std::printf("%s: %zu shots, lines of sight up to %.2f deg (radius %.2f deg), rms %.3f m\n%s%s",
              world.name, shots->size(), fit->coverage.highest_line_of_sight_deg,
              fit->coverage.radius_line_of_sight_deg, fit->rms_residual_m,
              fit->config_fragment.c_str(), fit->jet->config_fragment.c_str());

  // 3. Both fragments pasted; what the shots taught kept, not reset.
  const FiretrackConfig commissioned =
      parse_config(paste(paste(config_text, fit->config_fragment), fit->jet->config_fragment),
                   kConfigPath.string());
  ASSERT_EQ(commissioned.compensation_slopes.size(), fit->slopes.size());
  for (std::size_t i = 0; i < fit->slopes.size(); ++i) {
    EXPECT_NEAR(commissioned.compensation_slopes[i], fit->slopes[i], 1e-6) << "k" << i + 1;
  }
  // The daemon keeps the map and the jet's pairs in its aim map file; at the
  // restart with the new fragments it loads them as here: the pairs kept, the
  // bins, learned with the old compensation, left out with a warning.
  const std::filesystem::path map_file =
      std::filesystem::temp_directory_path() /
      ("firetrack_commissioning_" + std::to_string(::getpid()) + "_" + world.name + ".json");
  AimMapStore(map_file, shipped.control.aim_map,
              StoredCompensation{shipped.compensation_breakpoints_deg, shipped.compensation_slopes})
      .save(controller.aim_map(), stored_jet(controller.jet_learning()));
  ASSERT_FALSE(controller.aim_map().empty());
  const LoadedAimMap kept =
      AimMapStore(map_file, commissioned.control.aim_map,
                  StoredCompensation{commissioned.compensation_breakpoints_deg,
                                     commissioned.compensation_slopes})
          .load();
  std::filesystem::remove(map_file);
  ASSERT_TRUE(kept.warning);
  EXPECT_NE(kept.warning->find("learned with another [compensation]"), std::string::npos)
      << *kept.warning;
  EXPECT_TRUE(kept.map.empty());
  ASSERT_EQ(kept.jet.shots.size(), controller.jet_learning().shots().size());

  // 4. Incidents: the first shot before commissioning and after it.
  for (const FireAt& fire : kFires) {
    const sim::Scenario incident = incident_world(world, fire);
    const harness::IncidentReport before = harness::run_incident(shipped, incident);
    control::AimMap map = kept.map;
    std::vector<geometry::JetShot> jet = kept.jet.shots;
    harness::IncidentOptions learned;
    learned.aim_map = &map;
    learned.jet_shots = &jet;
    const harness::IncidentReport after = harness::run_incident(commissioned, incident, learned);
    ASSERT_EQ(before.fires.size(), 1u);
    ASSERT_TRUE(before.fires[0].first_landing_error_m) << harness::to_json(before).dump(1);
    ASSERT_TRUE(after.fires[0].first_landing_error_m) << harness::to_json(after).dump(1);
    std::printf(
        "%s: fire %.0f m at %.0f deg: first shot %.2f m from it before commissioning, "
        "%.2f m after\n",
        world.name, fire.range_m, fire.azimuth_deg, *before.fires[0].first_landing_error_m,
        *after.fires[0].first_landing_error_m);
    EXPECT_LT(*after.fires[0].first_landing_error_m, *before.fires[0].first_landing_error_m)
        << world.name << ": fire at " << fire.range_m << " m";
  }
}

INSTANTIATE_TEST_SUITE_P(Worlds, HilCommissioning,
                         ::testing::Values(
                             // scenarios/commissioning_shots.toml, the documented world: 0.7 MPa
                             // where 0.8 is configured.
                             World{"documented", ""},
                             // More drag, less exit speed and a weaker supply: short.
                             World{"heavy",
                                   "[water]\ndrag_scale = 1.3\nnozzle_velocity_coefficient = 0.92\n"
                                   "pressure_mpa = 0.75\n"}),
                         [](const ::testing::TestParamInfo<World>& info) {
                           return std::string(info.param.name);
                         });

}  // namespace
}  // namespace firetrack::app
