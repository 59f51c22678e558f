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
    fl::app::registerFlareCommands(app);
    fl::app::registerLensCommands(app);
    fl::app::registerReferenceCommands(app);
    fl::app::registerBenchCommands(app);
    fl::app::registerValidationCommands(app);
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        // CLI11 reports an unknown command word as "a subcommand is required": name it instead.
        if (argc > 1 && argv[1][0] != '-' && e.get_exit_code() != 0) {
            bool known = false;
            for (const CLI::App* sub : app.get_subcommands({}))
                known = known || sub->get_name() == argv[1];
            if (!known) {
                std::string names;
                for (const CLI::App* sub : app.get_subcommands({}))
                    names += " " + sub->get_name();
                std::fprintf(stderr, "flarelab: error: unknown command '%s'; commands:%s\n", argv[1], names.c_str());
                return fl::kExitUserError;
            }
        }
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
