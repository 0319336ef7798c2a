// placeholder: the study subcommand is being written.
#include "commands.hpp"

namespace riskplan::cli {

void register_study_command(CLI::App& /*app*/, int& /*exit_code*/) {}

}  // namespace riskplan::cli
