// placeholder: the export subcommand is being written.
#include "commands.hpp"

namespace riskplan::cli {

void register_export_command(CLI::App& /*app*/, int& /*exit_code*/) {}

}  // namespace riskplan::cli
