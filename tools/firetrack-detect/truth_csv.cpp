#include "truth_csv.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "common/cli_values.hpp"

namespace firetrack::tools {

namespace {

std::string trimmed(const std::string& text) {
  const auto first = text.find_first_not_of(" \t\r");
  if (first == std::string::npos) return {};
  const auto last = text.find_last_not_of(" \t\r");
  return text.substr(first, last - first + 1);
}

std::vector<std::string> fields_of(const std::string& line) {
  std::vector<std::string> fields;
  std::stringstream stream(line);
  for (std::string field; std::getline(stream, field, ',');) fields.push_back(trimmed(field));
  if (!line.empty() && line.back() == ',') fields.emplace_back();
  return fields;
}

}  // namespace

std::map<int, TruthLanding> read_truth_csv(const std::string& path) {
  std::ifstream file(path);
  if (!file) throw TruthCsvError(path + ": cannot be opened (missing or unreadable)");
  std::map<int, TruthLanding> truth;
  int line_number = 0;
  for (std::string raw; std::getline(file, raw);) {
    ++line_number;
    const std::string line = trimmed(raw);
    const std::string where = path + ":" + std::to_string(line_number) + ": ";
    if (line.empty() || line.front() == '#') continue;
    const std::vector<std::string> fields = fields_of(line);
    if (fields.size() == 3 && fields[0] == "frame") continue;  // the header
    if (fields.size() != 3) {
      throw TruthCsvError(where + "expected frame,u,v (or frame,out,out), got '" + line + "'");
    }
    const auto frame = parse_number(fields[0]);
    if (!frame || *frame < 0 || *frame != std::floor(*frame) || *frame > 1e9) {
      throw TruthCsvError(where + "the frame must be a whole number from 0, got '" + fields[0] +
                          "'");
    }
    const int index = static_cast<int>(*frame);
    TruthLanding landing;
    if (fields[1] == "out" && fields[2] == "out") {
      landing.in_view = false;
    } else {
      const auto u = parse_number(fields[1]);
      const auto v = parse_number(fields[2]);
      if (!u || !v) {
        throw TruthCsvError(where + "u and v must be numbers in pixels (or both 'out'), got '" +
                            fields[1] + "', '" + fields[2] + "'");
      }
      landing.landing_px = {*u, *v};
    }
    if (!truth.emplace(index, landing).second) {
      throw TruthCsvError(where + "frame " + std::to_string(index) + " is given twice");
    }
  }
  if (truth.empty()) throw TruthCsvError(path + ": holds no frame");
  return truth;
}

void add_to_score(const TruthLanding& truth, const ReportedLanding& reported, LandingScore& score) {
  if (!reported.judged) {
    ++score.reference_frames;
    return;
  }
  if (truth.in_view) {
    ++score.in_view_frames;
    if (!reported.in_view) return;
    ++score.found;
    score.errors_px.push_back(cv::norm(reported.landing_px - truth.landing_px));
    return;
  }
  ++score.out_of_view_frames;
  if (reported.out_of_view) ++score.reported_out_of_view;
  if (reported.in_view) ++score.landings_reported_out_of_view;
}

std::optional<double> error_quantile(std::vector<double> errors_px, double share) {
  if (errors_px.empty()) return std::nullopt;
  std::sort(errors_px.begin(), errors_px.end());
  const auto rank =
      static_cast<std::size_t>(std::ceil(share * static_cast<double>(errors_px.size())));
  return errors_px[std::clamp<std::size_t>(rank, 1, errors_px.size()) - 1];
}

}  // namespace firetrack::tools
