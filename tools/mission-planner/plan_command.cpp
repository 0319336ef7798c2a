// placeholder: the plan subcommand is being written.
#include "commands.hpp"

namespace riskplan::cli {

void register_plan_command(CLI::App& /*app*/, int& /*exit_code*/) {}

}  // namespace riskplan::cli
