// The representative hil subset (label hil_subset, tests/hil/CMakeLists.txt),
// which the default sanitizer pass runs instead of every hil test: the tests
// ctest selects by that label must strike every fault kind of the fault
// matrix, in every supervisor state, and prove every fault reason, so that
// a new fault kind, state or reason, or a renamed test, fails here until the
// subset covers it.

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "fault_matrix_cells.hpp"
#include "firetrack/control/supervisor_state.hpp"
#include "run_process.hpp"

namespace firetrack::hil {
namespace {

using control::SupervisorState;
using control::TransitionReason;

// The names of this build's tests with a label matching `label_regex`, as
// ctest selects them.
std::vector<std::string> tests_labelled(const std::string& label_regex) {
  const testing_support::ProcessResult listed =
      testing_support::run_process({FIRETRACK_CTEST_COMMAND, "--test-dir", FIRETRACK_BINARY_DIR,
                                    "-N", "-L", label_regex, "--show-only=json-v1"});
  EXPECT_EQ(listed.exit_status, 0) << listed.standard_error;
  const nlohmann::json listing = nlohmann::json::parse(listed.standard_output);
  std::vector<std::string> names;
  for (const nlohmann::json& test : listing.at("tests")) {
    names.push_back(test.at("name").get<std::string>());
  }
  return names;
}

// Fault reasons the matrix does not strike, and the hil test that proves
// each instead.
const std::map<TransitionReason, std::string> kProvedOutsideTheMatrix = {
    {TransitionReason::no_water_flow,
     "HilFault.NoWaterAtAllClosesTheValveAfterTheFlowConfirmTimeout"},
};

class HilSubset : public ::testing::Test {
 protected:
  void SetUp() override {
    names_ = tests_labelled("^hil_subset$");
    std::map<std::string, Cell> by_name;
    for (const Cell& cell : matrix_cells()) by_name[cell_name(cell)] = cell;
    // "Hil/FaultMatrix.Cell/<cell>  # GetParam() = <cell>"
    const std::string prefix = "Hil/FaultMatrix.Cell/";
    for (const std::string& name : names_) {
      if (name.rfind(prefix, 0) != 0) continue;
      const std::string cell = name.substr(prefix.size(), name.find(' ') - prefix.size());
      const auto found = by_name.find(cell);
      ASSERT_NE(found, by_name.end()) << name << " is no cell of the fault matrix";
      cells_.push_back(found->second);
    }
  }

  bool has_test(const std::string& name) const {
    return std::find(names_.begin(), names_.end(), name) != names_.end();
  }

  std::vector<std::string> names_;
  std::vector<Cell> cells_;  // the subset's fault matrix cells
};

TEST_F(HilSubset, StrikesEveryFaultKindOfTheMatrix) {
  std::set<std::string> kinds;
  for (const Cell& cell : matrix_cells()) kinds.insert(std::string(name(cell.strike)));
  for (const Cell& cell : cells_) kinds.erase(std::string(name(cell.strike)));
  for (const std::string& kind : kinds) ADD_FAILURE() << "no cell of the subset strikes " << kind;
}

TEST_F(HilSubset, StrikesInEverySupervisorState) {
  for (int index = 0; index < control::kSupervisorStateCount; ++index) {
    const std::string_view state = control::name(static_cast<SupervisorState>(index));
    const bool struck = std::any_of(cells_.begin(), cells_.end(),
                                    [&](const Cell& cell) { return name(cell.where) == state; });
    EXPECT_TRUE(struck) << "no cell of the subset strikes in " << state;
  }
}

TEST_F(HilSubset, ProvesEveryFaultReason) {
  for (std::size_t index = 0; index < control::kTransitionReasonCount; ++index) {
    const auto reason = static_cast<TransitionReason>(index);
    if (!control::is_fault_reason(reason)) continue;
    const bool struck = std::any_of(cells_.begin(), cells_.end(), [&](const Cell& cell) {
      return fault_reason(cell.strike) == reason;
    });
    const auto elsewhere = kProvedOutsideTheMatrix.find(reason);
    const bool proved = elsewhere != kProvedOutsideTheMatrix.end() && has_test(elsewhere->second);
    EXPECT_TRUE(struck || proved) << "nothing in the subset proves the fault reason "
                                  << control::name(reason);
  }
}

TEST_F(HilSubset, HoldsEverySafeStateVariant) {
  for (const Variant variant : {Variant::stop, Variant::keep_water, Variant::stop_and_disable}) {
    const bool held = std::any_of(cells_.begin(), cells_.end(),
                                  [&](const Cell& cell) { return cell.variant == variant; });
    EXPECT_TRUE(held) << "no cell of the subset is configured " << name(variant);
  }
}

TEST_F(HilSubset, StaysASmallPartOfTheHilTests) {
  // The point of the subset is CI's time: under the sanitizers a hil test
  // takes about 9 s, the whole label a quarter of an hour.
  const std::size_t hil = tests_labelled("^hil$").size();
  ASSERT_GT(hil, 0u);
  EXPECT_LE(names_.size() * 8, hil) << names_.size() << " of " << hil << " hil tests";
}

}  // namespace
}  // namespace firetrack::hil
