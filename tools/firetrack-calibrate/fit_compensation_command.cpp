// `firetrack-calibrate fit-compensation`: the eq 9 slopes fitted to test
// shots (firetrack_calibration_shots does the work), printed as one JSON
// object with the residuals and the [compensation] fragment for the config;
// and the real jet's drag and velocity coefficient fitted to the same shots,
// with its reach and the [jet] fragment.

#include <cmath>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "common/cli_values.hpp"
#include "firetrack/app/calibration/shots_fit.hpp"
#include "firetrack/app/config/config.hpp"
#include "firetrack/config/config_error.hpp"
#include "subcommand_registry.hpp"

namespace firetrack::tools {

namespace {

constexpr int kExitBadInput = 2;

// "a,b,c" as finite numbers, or nullopt.
std::optional<std::vector<double>> parse_list(std::string_view text) {
  std::vector<double> values;
  while (true) {
    const std::size_t comma = text.find(',');
    const auto value = parse_number(text.substr(0, comma));
    if (!value) return std::nullopt;
    values.push_back(*value);
    if (comma == std::string_view::npos) return values;
    text.remove_prefix(comma + 1);
  }
}

// "WxH" in pixels, or nullopt.
std::optional<std::array<int, 2>> parse_size(std::string_view text) {
  const std::size_t cross = text.find('x');
  if (cross == std::string_view::npos) return std::nullopt;
  const auto width = parse_number(text.substr(0, cross));
  const auto height = parse_number(text.substr(cross + 1));
  if (!width || !height || *width != std::floor(*width) || *height != std::floor(*height)) {
    return std::nullopt;
  }
  return std::array<int, 2>{static_cast<int>(*width), static_cast<int>(*height)};
}

// "all" (filled in once the breakpoints are known: empty here) or 1-based
// numbers "a,b" as 0-based indices, or nullopt.
std::optional<std::vector<std::size_t>> parse_free_breakpoints(std::string_view text) {
  if (text == "all") return std::vector<std::size_t>{};
  const auto numbers = parse_list(text);
  if (!numbers) return std::nullopt;
  std::vector<std::size_t> indices;
  for (const double number : *numbers) {
    if (number < 1.0 || number != std::floor(number) || number > 64.0) return std::nullopt;
    indices.push_back(static_cast<std::size_t>(number) - 1);
  }
  return indices;
}

// The coverage report: per segment the shots (numbered from 1), their
// spread and residuals; the highest line of sight against the radius's.
nlohmann::json coverage_json(const app::calibration::ShotsCoverage& coverage) {
  nlohmann::json segments = nlohmann::json::array();
  for (std::size_t i = 0; i < coverage.segments.size(); ++i) {
    const app::calibration::SegmentCoverage& segment = coverage.segments[i];
    std::vector<std::size_t> numbers;
    for (const std::size_t shot : segment.shots) numbers.push_back(shot + 1);
    segments.push_back({{"segment", i + 1},
                        {"from_deg", segment.from_deg},
                        {"to_deg", segment.to_deg ? nlohmann::json(*segment.to_deg) : nullptr},
                        {"shot_count", segment.shots.size()},
                        {"shots", numbers},
                        {"lowest_deg", segment.lowest_deg},
                        {"highest_deg", segment.highest_deg},
                        {"spread_deg", segment.spread_deg},
                        {"rms_residual_deg", segment.rms_residual_deg},
                        {"rms_residual_m", segment.rms_residual_m},
                        {"max_abs_residual_m", segment.max_abs_residual_m}});
  }
  return {{"segments", std::move(segments)},
          {"highest_shot", coverage.highest_shot + 1},
          {"highest_line_of_sight_deg", coverage.highest_line_of_sight_deg},
          {"monitoring_radius_m", coverage.monitoring_radius_m},
          {"radius_line_of_sight_deg", coverage.radius_line_of_sight_deg},
          {"extrapolation_deg", coverage.extrapolation_deg},
          {"max_extrapolation_deg", coverage.max_extrapolation_deg}};
}

int fail(const std::string& message) {
  std::cerr << "firetrack-calibrate fit-compensation: " << message << '\n';
  return kExitBadInput;
}

class FitCompensationCommand : public Subcommand {
 public:
  CLI::App* add(CLI::App& app) override {
    CLI::App* command = app.add_subcommand(
        "fit-compensation",
        "eq 9 slopes and the jet fitted to test shots: slopes, residuals, the [compensation] "
        "fragment; drag, velocity coefficient, reach, the [jet] fragment");
    command->add_option("--shots", shots_path_, "TOML file of [[shot]] tables")->required();
    command->add_option("--config", config_path_, "firetrack TOML configuration")->required();
    command->add_option("--breakpoints", breakpoints_text_,
                        "line-of-sight breakpoints a,b,c in degrees (default: the config's)");
    command->add_option("--fit-breakpoints", free_breakpoints_text_,
                        "fit these breakpoints too, 1-based a,b (or 'all': every one but the "
                        "last), starting from --breakpoints or the config's");
    command->add_option("--write-fragment", fragment_path_,
                        "write the [compensation] section to this file");
    command->add_option("--write-jet-fragment", jet_fragment_path_,
                        "write the fitted [jet] section to this file");
    command->add_option("--plot", plot_path_, "draw shots and fitted curve to this PNG");
    command->add_option("--plot-size", plot_size_text_,
                        "plot size WxH in pixels (default 900x600)");
    command->add_flag("--allow-extrapolation", options_.allow_extrapolation,
                      "take a fit whose highest shot falls short of the monitoring radius by "
                      "more than [control.test_shots] max_extrapolation_deg (still warned)");
    return command;
  }

  int run() override {
    app::calibration::ShotsFitOptions options = options_;
    if (!breakpoints_text_.empty()) {
      const auto breakpoints = parse_list(breakpoints_text_);
      if (!breakpoints) {
        return fail("--breakpoints: expected numbers separated by commas, got '" +
                    breakpoints_text_ + "'");
      }
      options.breakpoints_deg = *breakpoints;
    }
    if (!free_breakpoints_text_.empty()) {
      const auto free = parse_free_breakpoints(free_breakpoints_text_);
      if (!free) {
        return fail(
            "--fit-breakpoints: expected 'all' or breakpoint numbers from 1 separated by "
            "commas, got '" +
            free_breakpoints_text_ + "'");
      }
      options.free_breakpoints = *free;
    }
    const auto plot_size = parse_size(plot_size_text_);
    if (!plot_size)
      return fail("--plot-size: expected WxH in pixels, got '" + plot_size_text_ + "'");

    std::optional<app::FiretrackConfig> config;
    try {
      config.emplace(app::load_config(config_path_));
    } catch (const config::ConfigError& error) {
      return fail(error.what());
    }
    const auto shots = app::calibration::load_shots(shots_path_);
    if (!shots) return fail(shots.error());
    std::cerr << "fitting " << shots->size() << " shots from " << shots_path_ << '\n';
    if (free_breakpoints_text_ == "all") {
      const std::size_t count = options.breakpoints_deg.empty()
                                    ? config->compensation_breakpoints_deg.size()
                                    : options.breakpoints_deg.size();
      for (std::size_t index = 0; index + 1 < count; ++index) {
        options.free_breakpoints.push_back(index);
      }
    }
    const auto fit = app::calibration::fit_shots(*shots, *config, options);
    if (!fit) return fail(shots_path_ + ": " + fit.error());
    for (const std::string& warning : fit->warnings) std::cerr << "warning: " << warning << '\n';

    nlohmann::json output = {
        {"shots_file", shots_path_},
        {"breakpoints_deg", fit->breakpoints_deg},
        {"slopes", fit->slopes},
        {"rms_residual_deg", fit->rms_residual_deg},
        {"rms_residual_m", fit->rms_residual_m},
        {"max_abs_residual_m", fit->max_abs_residual_m},
        {"config_fragment", fit->config_fragment},
    };
    output["coverage"] = coverage_json(fit->coverage);
    output["warnings"] = fit->warnings;
    nlohmann::json per_shot = nlohmann::json::array();
    for (std::size_t i = 0; i < fit->shots.size(); ++i) {
      const auto& shot = fit->shots[i];
      per_shot.push_back({{"shot", i + 1},
                          {"line", shot.line},
                          {"command_theta2_deg", shot.command_theta2_deg},
                          {"line_of_sight_deg", shot.line_of_sight_deg},
                          {"observed_compensation_deg", shot.observed_compensation_deg},
                          {"fitted_compensation_deg", shot.fitted_compensation_deg},
                          {"residual_deg", shot.residual_deg},
                          {"residual_m", shot.residual_m}});
    }
    output["shots"] = std::move(per_shot);
    if (fit->jet) {
      output["jet"] = {{"drag_per_m", fit->jet->drag_per_m},
                       {"nozzle_velocity_coefficient", fit->jet->nozzle_velocity_coefficient},
                       {"drag_at_bound", fit->jet->drag_at_bound},
                       {"velocity_coefficient_at_bound", fit->jet->velocity_coefficient_at_bound},
                       {"rms_residual_m", fit->jet->rms_residual_m},
                       {"residuals_m", fit->jet->residuals_m},
                       {"reach_m", fit->jet->reach_m},
                       {"config_fragment", fit->jet->config_fragment}};
    } else {
      output["jet"] = nullptr;
      output["jet_refusal"] = fit->jet_refusal;
    }
    if (fit->start_rms_residual_deg) {
      output["start_breakpoints_deg"] = fit->start_breakpoints_deg;
      output["start_rms_residual_deg"] = *fit->start_rms_residual_deg;
    }

    if (!jet_fragment_path_.empty() && !fit->jet) {
      return fail("--write-jet-fragment: the jet could not be fitted: " + fit->jet_refusal);
    }
    // The plot first: a fragment is only left behind by a run that succeeds.
    if (!plot_path_.empty()) {
      const auto plotted =
          app::calibration::write_fit_plot(*fit, plot_path_, (*plot_size)[0], (*plot_size)[1]);
      if (!plotted) return fail(plotted.error());
      output["plot_file"] = plot_path_;
    }
    if (!fragment_path_.empty()) {
      std::ofstream file(fragment_path_);
      file << fit->config_fragment;
      if (!file.flush()) return fail("cannot write the fragment to " + fragment_path_);
      output["fragment_file"] = fragment_path_;
    }
    if (!jet_fragment_path_.empty()) {
      std::ofstream file(jet_fragment_path_);
      file << fit->jet->config_fragment;
      if (!file.flush()) return fail("cannot write the jet fragment to " + jet_fragment_path_);
      output["jet_fragment_file"] = jet_fragment_path_;
    }
    std::cout << output.dump() << '\n';
    return 0;
  }

 private:
  std::string shots_path_;
  std::string config_path_;
  std::string breakpoints_text_;
  std::string free_breakpoints_text_;
  std::string fragment_path_;
  std::string jet_fragment_path_;
  std::string plot_path_;
  std::string plot_size_text_ = "900x600";
  app::calibration::ShotsFitOptions options_;
};

static RegisterSubcommand<FitCompensationCommand> registered;

}  // namespace

}  // namespace firetrack::tools
