#include "optics/ghosts.h"

#include "core/error.h"
#include "core/text_file.h"

#include <algorithm>

namespace fl::optics {

std::vector<Ghost> enumerateGhosts(const Lens& lens) {
    std::vector<Ghost> ghosts;
    const int n = static_cast<int>(lens.surfaces.size());
    for (int a = 0; a < n; ++a) {
        if (lens.surfaces[static_cast<size_t>(a)].isStop()) continue;
        for (int b = 0; b < a; ++b)
            if (!lens.surfaces[static_cast<size_t>(b)].isStop()) ghosts.push_back({a, b});
    }
    return ghosts;
}

bool crossesStopThrice(const Lens& lens, const Ghost& g) {
    const int s = lens.stopIndex();
    return s >= 0 && g.b < s && s < g.a;
}

std::string ghostLabel(const Ghost& g) { return std::to_string(g.a + 1) + "," + std::to_string(g.b + 1); }

Ghost parseGhost(const Lens& lens, const std::string& text) {
    const size_t comma = text.find(',');
    long x = 0, y = 0;
    if (comma == std::string::npos || !parseInt(trim(text.substr(0, comma)), x) || !parseInt(trim(text.substr(comma + 1)), y))
        throwUserError("--ghost '" + text + "': expected two surface numbers A,B");
    const long n = static_cast<long>(lens.surfaces.size());
    if (x < 1 || y < 1 || x > n || y > n || x == y)
        throwUserError("--ghost '" + text + "': surfaces must be two different numbers in 1.." + std::to_string(n));
    Ghost g{static_cast<int>(std::max(x, y) - 1), static_cast<int>(std::min(x, y) - 1)};
    if (lens.surfaces[static_cast<size_t>(g.a)].isStop() || lens.surfaces[static_cast<size_t>(g.b)].isStop())
        throwUserError("--ghost '" + text + "': the aperture stop does not reflect");
    return g;
}

std::vector<PathStep> directPath(const Lens& lens) {
    std::vector<PathStep> p;
    for (int i = 0; i < static_cast<int>(lens.surfaces.size()); ++i) p.push_back({i, false});
    return p;
}

std::vector<PathStep> ghostPath(const Lens& lens, const Ghost& g) {
    std::vector<PathStep> p;
    for (int i = 0; i < g.a; ++i) p.push_back({i, false});
    p.push_back({g.a, true});
    for (int i = g.a - 1; i > g.b; --i) p.push_back({i, false});
    p.push_back({g.b, true});
    for (int i = g.b + 1; i < static_cast<int>(lens.surfaces.size()); ++i) p.push_back({i, false});
    return p;
}

} // namespace fl::optics
