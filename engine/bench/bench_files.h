#pragma once
// The benchmark's files in its output folder (each written atomically):
//   results.csv / results.json  - one row per lens, sun angle and method (every numeric column finite)
//   ghosts.csv                   - per method, the error of each of the reference's brightest ghosts
//   references.csv               - per lens and sun angle: the reference's rays, time and noise
//   chart-<lens>-<sun>.dat       - gnuplot data: one block per series (wall ms, L1), then the Pareto front;
//                                  drawn by scripts/plot_bench.sh into .png and .svg

#include "bench/flare_bench.h"

#include <filesystem>
#include <vector>

namespace fl::bench {

// Points not dominated by another (less or equal in both, less in one); ties keep both.
std::vector<bool> paretoFront(const std::vector<double>& timeMs, const std::vector<double>& error);

void writeFlareBenchFiles(const std::filesystem::path& dir, const FlareBenchResult& result);

// A number as the benchmarks' CSV files write it (6 significant digits; -1 for a non-finite value, which the
// writers refuse before they get here), and `values` appended to a CSV line, each after a comma.
std::string csvNumber(double v);
void appendCsvNumbers(std::string& line, const std::vector<double>& values);

// A file-name-safe form of a lens name or a number ("nikon-28-75mm", "10deg").
std::string fileStem(const std::string& text);

// Writes `lines` to path atomically.
void writeTextFile(const std::filesystem::path& path, const std::string& text);

} // namespace fl::bench
