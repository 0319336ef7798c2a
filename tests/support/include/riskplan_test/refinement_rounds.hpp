#pragma once
// The sequential correction's stopping rules (PlanPipeline::refine_rounds, issue 14), checked on
// a refinement's round log: an accepted round that lowers the exact objective by less than 2% is
// the last (unless its start broke an exact check), and once a round was accepted no later round
// halves the trust region. Header-only: its users link riskplan::optimizer, the support library
// does not.

#include <gtest/gtest.h>

#include <cstddef>
#include <optional>
#include <string>

#include "riskplan/optimizer/nlp_solver.hpp"

namespace riskplan::test {

inline void expect_rounds_follow_the_stopping_rules(const RefinementResult& r,
                                                    const std::string& what) {
  ASSERT_EQ(r.round_log.size(), r.rounds) << what;
  std::size_t iterations = 0;
  std::optional<double> accepted_trust;
  for (std::size_t i = 0; i < r.round_log.size(); ++i) {
    const RefinementRound& round = r.round_log[i];
    iterations += round.iterations;
    if (accepted_trust) {
      EXPECT_GE(round.trust_fraction, *accepted_trust) << what << " round " << i;
    }
    if (!round.accepted) {
      EXPECT_EQ(round.final_objective, round.start_objective) << what << " round " << i;
      continue;
    }
    if (!accepted_trust)
      accepted_trust = round.trust_fraction;
    const bool last = i + 1 == r.round_log.size();
    if (!last && round.start_violations == 0) {
      EXPECT_LE(round.final_objective, 0.98 * round.start_objective) << what << " round " << i;
    }
  }
  EXPECT_EQ(iterations, r.summary.iterations) << what;
}

}  // namespace riskplan::test
