// flarelab: the command-line front. Thin by design: every command lives in engine/ and is wired here.
#include "commands.h"

#include "core/error.h"

#include <cstdio>
#include <exception>

namespace fl::app {
int& commandExitCode() {
    static int code = kExitOk;
    return code;
}
} // namespace fl::app

int main(int argc, char** argv) {
    CLI::App app{"flarelab: physically based lens flare and a lab for lights and materials"};
    app.set_version_flag("--version", std::string("flarelab ") + FLARELAB_VERSION);
    app.require_subcommand(1);
    fl::app::registerDevicesCommand(app);
    fl::app::registerFrameCommands(app);
    fl::app::registerLensCommands(app);
    fl::app::registerReferenceCommands(app);
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        return app.exit(e);
    } catch (const fl::UserError& e) {
        std::fprintf(stderr, "flarelab: error: %s\n", e.what());
        return fl::kExitUserError;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "flarelab: failure: %s\n", e.what());
        return fl::kExitRuntime;
    }
    return fl::app::commandExitCode();
}
