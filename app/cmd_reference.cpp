// flarelab reference ghosts: the brute-force Monte Carlo ghost reference.
#include "commands.h"

namespace fl::app {

void registerReferenceCommands(CLI::App& app) {
    app.add_subcommand("reference", "Brute-force references")->require_subcommand(1);
}

} // namespace fl::app
