// flarelab lens info|draw|convert: the optics core on the command line.
#include "commands.h"

namespace fl::app {

void registerLensCommands(CLI::App& app) {
    app.add_subcommand("lens", "Lens prescriptions: info, draw, convert")->require_subcommand(1);
}

} // namespace fl::app
