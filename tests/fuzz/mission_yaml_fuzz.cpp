// libFuzzer target: the mission YAML loader (parse_mission), with layer paths resolved against
// missions/examples so that valid documents reach the layer, trajectory and map checks.

#include "fuzz_support.hpp"
#include "riskplan/missions/mission.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return riskplan::fuzz::run_refusing([&] {
    riskplan::parse_mission(riskplan::fuzz::text_of(data, size), RISKPLAN_FUZZ_EXAMPLES_DIR,
                            "fuzz.yaml");
  });
}
