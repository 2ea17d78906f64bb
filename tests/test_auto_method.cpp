// integrator.method auto on the slipping brake turns (issue 19 item 4): a brake factor too small to lock
// the drum (kb = 1.1) keeps the drum slipping against the regularised inner track, a mode dopri5 can only
// follow at its stability limit (~75 000 right-hand sides over 10 s); auto hands it to CVODE and must
// cost about what a locking case costs, with the same physics as a tight dopri5 run.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "trackdyn/analysis/run.hpp"
#include "trackdyn/scenarios/registry.hpp"

namespace {
using namespace trackdyn;

const std::string kBrakeTurn = TRACKDYN_EXAMPLES_DIR "/scenarios/brake_turn_kb1.3.yaml";

analysis::RunOutcome run(double kb, const std::vector<std::string>& sets) {
  std::vector<std::string> all{"drive.cletrac.brake_factor=" + std::to_string(kb)};
  all.insert(all.end(), sets.begin(), sets.end());
  return analysis::run_prepared(analysis::prepare_scenario(kBrakeTurn, all));
}

double summary(const analysis::RunOutcome& r, const std::string& name) {
  for (const auto& v : r.summary)
    if (v.name == name && v.value) return *v.value;
  ADD_FAILURE() << "no summary value " << name;
  return 0.0;
}

TEST(AutoMethod, SlippingBrakeTurnCostsWithinASmallFactorOfALockingOne) {
  const auto slipping = run(1.1, {});
  const auto locking = run(1.3, {});
  ASSERT_EQ(slipping.result.status, sim::Status::Completed) << slipping.result.message;
  ASSERT_EQ(locking.result.status, sim::Status::Completed) << locking.result.message;
  EXPECT_LE(slipping.result.stats.rhs_evaluations, 2 * locking.result.stats.rhs_evaluations);
  ASSERT_GE(slipping.result.stats.methods.size(), 2u);  // the stretch held by stability went to CVODE
  EXPECT_EQ(slipping.result.stats.methods[1].method, "cvode");
  // The drum never locks with kb = 1.1 (that is why it is stiff throughout).
  for (const auto& e : slipping.result.events) EXPECT_NE(e.what, "brake locked");
  // dopri5 alone follows the slipping drum at its stability limit: over 20 times the work.
  const auto explicit_only = run(1.1, {"integrator.method=dopri5"});
  EXPECT_GT(explicit_only.result.stats.rhs_evaluations, 20 * slipping.result.stats.rhs_evaluations);
}

TEST(AutoMethod, SlippingBrakeTurnKeepsItsPhysicsToTheTolerance) {
  const auto fast = run(1.1, {});
  const auto tight = run(1.1, {"integrator.method=dopri5", "integrator.relative_tolerance=1e-10",
                               "integrator.absolute_tolerance=1e-12"});
  ASSERT_EQ(tight.result.status, sim::Status::Completed) << tight.result.message;
  for (const char* name : {"speed_mps_final", "yaw_rate_radps_final", "side_slip_deg_max_abs"}) {
    const double a = summary(fast, name), b = summary(tight, name);
    EXPECT_NEAR(a, b, 1e-6 * std::abs(b) + 1e-9) << name;  // integrator.relative_tolerance = 1e-6
  }
  ASSERT_EQ(fast.result.final_state.size(), tight.result.final_state.size());
  for (std::size_t i = 0; i < fast.result.final_state.size(); ++i)
    EXPECT_NEAR(fast.result.final_state[i], tight.result.final_state[i], 1e-6 * std::abs(tight.result.final_state[i]) + 1e-8)
        << "state " << i;
}

}  // namespace
