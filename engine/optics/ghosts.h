#pragma once
// Two-bounce ghosts (Hullin et al. 2011): light reflects at surface a going back toward the object, then
// at an earlier surface b < a going forward again, and reaches the sensor. The stop and the sensor do not
// reflect; the front surface does. With n reflecting surfaces there are n (n - 1) / 2 ghosts.

#include "optics/lens.h"

#include <string>
#include <vector>

namespace fl::optics {

struct Ghost {
    int a = 0; // index in Lens::surfaces of the first reflection (the later surface)
    int b = 0; // index of the second reflection, b < a
    bool operator==(const Ghost&) const = default;
};

// All ghosts, ordered by a then b.
std::vector<Ghost> enumerateGhosts(const Lens& lens);
// Whether the ghost's path crosses the stop three times (b < stop < a).
bool crossesStopThrice(const Lens& lens, const Ghost& g);
// "A,B" with 1-based surface numbers counted over all surfaces (the stop included), as in `lens info`.
std::string ghostLabel(const Ghost& g);
// Parses "A,B" (1-based, A > B or B > A) into a ghost of this lens; throws UserError when not a ghost.
Ghost parseGhost(const Lens& lens, const std::string& text);

// One step of a sequential path through the lens.
struct PathStep {
    int surface = 0;
    bool reflect = false;
};
// The direct path (all surfaces in order) and a ghost's path: 0..a, (reflect a), a-1..b, (reflect b), b+1..last.
std::vector<PathStep> directPath(const Lens& lens);
std::vector<PathStep> ghostPath(const Lens& lens, const Ghost& g);

} // namespace fl::optics
