#pragma once
// Each command file registers its subcommands on the root CLI::App. Commands report bad input by throwing
// fl::UserError; main() turns that into a message and exit code 1.

#include <CLI/CLI.hpp>

namespace fl::app {

void registerDevicesCommand(CLI::App& app);
void registerFrameCommands(CLI::App& app); // capture, view, render
void registerFlareCommands(CLI::App& app); // flare compare (GPU ghosts against the reference)
void registerLensCommands(CLI::App& app);        // lens info|draw|convert (optics)
void registerReferenceCommands(CLI::App& app);   // reference ghosts (optics)
void registerBenchCommands(CLI::App& app);       // bench frame (and the flare benchmarks)
void registerBenchFlareCommands(CLI::App& bench); // bench flare|stability (cmd_bench_flare.cpp)
void registerValidationCommands(CLI::App& app);  // reference cycles, compare (after registerReferenceCommands)

// The exit code a command asks main() to return (validation messages turn it non-zero).
int& commandExitCode();

} // namespace fl::app
