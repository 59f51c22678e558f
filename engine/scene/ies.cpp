#include "scene/ies.h"

#include "core/error.h"
#include "core/input_limits.h"
#include "core/text_file.h"

#include <algorithm>
#include <cctype>
#include <cmath>

namespace fl::scene {
namespace {

struct Token {
    std::string text;
    int line;
};

std::string upper(std::string s) {
    for (char& c : s) c = char(std::toupper((unsigned char)c));
    return s;
}

// Reads the numbers after the TILT line, remembering the line of each for messages.
class NumberReader {
public:
    NumberReader(const std::vector<std::string>& lines, size_t first, std::string path)
        : path_(std::move(path)), lastLine_(int(lines.size())) {
        for (size_t i = first; i < lines.size(); ++i) {
            std::string line = lines[i];
            std::replace(line.begin(), line.end(), ',', ' '); // some writers separate with commas
            for (auto& t : splitWhitespace(line)) tokens_.push_back({t, int(i + 1)});
        }
    }
    double next(const std::string& what) {
        if (pos_ >= tokens_.size())
            throwUserError(path_, lastLine_, "truncated: file ends where " + what + " was expected");
        const Token& t = tokens_[pos_++];
        double v;
        if (!parseDouble(t.text, v))
            throwUserError(path_, t.line, "'" + t.text + "' is not a number (" + what + ")");
        return v;
    }
    int nextCount(const std::string& what, int minimum, uint64_t maximum = 100000) {
        int line = pos_ < tokens_.size() ? tokens_[pos_].line : lastLine_;
        double v = next(what);
        if (v != std::floor(v) || v < minimum || v > 1e9)
            throwUserError(path_, line, what + " must be a whole number >= " + std::to_string(minimum) +
                                            ", not " + tokens_[pos_ - 1].text);
        limits::checkAtMost(path_, line, what, uint64_t(v), maximum);
        return int(v);
    }
    // Before allocating `count` values: the file must still hold them.
    void expectRemaining(uint64_t count, int line, const std::string& what) const {
        if (remaining() < count)
            throwUserError(path_, line, "truncated: " + what + " need " + std::to_string(count) +
                                            " numbers, the file holds " + std::to_string(remaining()) + " more");
    }
    // The same for the angles and the candela table, named as the value where the file ends (as reading
    // them one by one would say, but before the table is allocated).
    void expectAnglesAndTable(uint64_t nV, uint64_t nH) const {
        const uint64_t r = remaining();
        if (r >= nV + nH + nV * nH) return;
        std::string what;
        if (r < nV) what = "vertical angle " + std::to_string(r + 1) + " of " + std::to_string(nV);
        else if (r < nV + nH) what = "horizontal angle " + std::to_string(r - nV + 1) + " of " + std::to_string(nH);
        else what = "candela value " + std::to_string(r - nV - nH + 1) + " of " + std::to_string(nV * nH);
        throwUserError(path_, lastLine_, "truncated: file ends where " + what + " was expected");
    }
    int line() const { return pos_ < tokens_.size() ? tokens_[pos_].line : lastLine_; }
    int previousLine() const { return pos_ > 0 ? tokens_[pos_ - 1].line : lastLine_; }
    size_t remaining() const { return tokens_.size() - pos_; }

private:
    std::string path_;
    int lastLine_;
    std::vector<Token> tokens_;
    size_t pos_ = 0;
};

void readAngles(NumberReader& in, const std::string& path, int count, const std::string& what,
                std::vector<double>& out) {
    int line = in.line();
    out.resize(count);
    for (int i = 0; i < count; ++i) {
        out[i] = in.next(what + " " + std::to_string(i + 1) + " of " + std::to_string(count));
        if (i > 0 && !(out[i] > out[i - 1]))
            throwUserError(path, in.previousLine(), what + "s must increase (" + std::to_string(out[i - 1]) +
                                                        " then " + std::to_string(out[i]) + ")");
    }
    (void)line;
}

void checkRanges(const IesProfile& p, int vLine, int hLine) {
    double v0 = p.verticalDeg.front(), v1 = p.verticalDeg.back();
    double h0 = p.horizontalDeg.front(), h1 = p.horizontalDeg.back();
    if (p.type == IesPhotometricType::C) {
        if (v0 < 0.0 || v1 > 180.0)
            throwUserError(p.path, vLine, "type C vertical angles must lie in 0..180");
        bool full = h0 == 0.0 && (h1 == 0.0 || h1 == 90.0 || h1 == 180.0 || h1 == 360.0);
        bool halfAt90 = h0 == 90.0 && h1 == 270.0;
        if (!full && !halfAt90)
            throwUserError(p.path, hLine,
                           "type C horizontal angles must run 0..0, 0..90, 0..180, 0..360 or 90..270");
    } else {
        if (v0 < -90.0 || v1 > 90.0)
            throwUserError(p.path, vLine, "type B vertical angles must lie in -90..90");
        if (!((h0 == -90.0 || h0 == 0.0) && h1 == 90.0) && !(h0 == 0.0 && h1 == 0.0))
            throwUserError(p.path, hLine, "type B horizontal angles must run -90..90 or 0..90");
    }
}

// Index and weight of x on the increasing grid g; false outside it.
bool locate(const std::vector<double>& g, double x, size_t& i, double& w) {
    if (g.size() == 1) {
        i = 0;
        w = 0.0;
        return std::abs(x - g[0]) < 1e-9;
    }
    if (x < g.front() - 1e-9 || x > g.back() + 1e-9) return false;
    auto it = std::upper_bound(g.begin(), g.end(), x);
    i = size_t(std::clamp<long>(long(it - g.begin()) - 1, 0, long(g.size()) - 2));
    w = std::clamp((x - g[i]) / (g[i + 1] - g[i]), 0.0, 1.0);
    return true;
}

} // namespace

IesProfile parseIes(const std::vector<std::string>& lines, const std::string& path) {
    IesProfile p;
    p.path = path;
    size_t i = 0;
    if (!lines.empty()) {
        std::string first = upper(trim(lines[0]));
        if (first.rfind("IESNA", 0) == 0 || first.rfind("IES:", 0) == 0) {
            auto colon = first.find(':');
            p.version = colon == std::string::npos ? first : first.substr(colon + 1);
            i = 1;
        }
    }
    for (; i < lines.size(); ++i) {
        std::string t = upper(trim(lines[i]));
        if (t.rfind("TILT", 0) == 0) break;
    }
    if (i == lines.size()) throwUserError(path, int(lines.size()), "no TILT= line");
    int tiltLine = int(i + 1);
    std::string tiltLineText = trim(lines[i]);
    auto eq = tiltLineText.find('=');
    if (eq == std::string::npos) throwUserError(path, tiltLine, "bad TILT line (expected TILT=NONE)");
    std::string tilt = trim(tiltLineText.substr(eq + 1));
    std::string tiltUpper = upper(tilt);
    NumberReader in(lines, i + 1, path);
    if (tiltUpper == "INCLUDE") {
        in.next("TILT lamp-to-luminaire geometry");
        const int tiltCountLine = in.line();
        int n = in.nextCount("number of TILT angles", 1, limits::kMaxIesTiltAngles);
        in.expectRemaining(2 * uint64_t(n), tiltCountLine, "the TILT angles and factors");
        p.tiltAnglesDeg.resize(n);
        p.tiltFactors.resize(n);
        for (auto& a : p.tiltAnglesDeg) a = in.next("TILT angle");
        for (auto& f : p.tiltFactors) f = in.next("TILT multiplying factor");
    } else if (tiltUpper.empty()) {
        throwUserError(path, tiltLine, "bad TILT line: no value after '=' (expected NONE or INCLUDE)");
    } else if (tiltUpper != "NONE") {
        throwUserError(path, tiltLine, "TILT=" + tilt + ": external tilt files are not supported "
                                       "(use TILT=NONE or TILT=INCLUDE)");
    }

    in.nextCount("number of lamps", 1);
    p.lumensPerLamp = in.next("lumens per lamp");
    const int multiplierLine = in.line();
    double multiplier = in.next("candela multiplier");
    if (!(multiplier > 0.0))
        throwUserError(path, multiplierLine, "the candela multiplier must be > 0, not " + std::to_string(multiplier));
    int countLine = in.line();
    int nV = in.nextCount("number of vertical angles", 1, limits::kMaxIesAnglesPerAxis);
    int nH = in.nextCount("number of horizontal angles", 1, limits::kMaxIesAnglesPerAxis);
    limits::checkAtMost(path, countLine, "the number of candela values (vertical x horizontal angles)",
                        uint64_t(nV) * uint64_t(nH), limits::kMaxIesCandelaValues);
    int typeLine = in.line();
    int type = in.nextCount("photometric type", 1);
    if (type == 3) throwUserError(path, typeLine, "photometric type A (3) is not supported");
    if (type != 1 && type != 2)
        throwUserError(path, typeLine, "photometric type must be 1 (C), 2 (B) or 3 (A), not " +
                                           std::to_string(type));
    p.type = IesPhotometricType(type);
    in.next("units type");
    in.next("luminaire width");
    in.next("luminaire length");
    in.next("luminaire height");
    const int ballastLine = in.line();
    double ballast = in.next("ballast factor");
    if (!(ballast > 0.0))
        throwUserError(path, ballastLine, "the ballast factor must be > 0, not " + std::to_string(ballast));
    in.next("ballast-lamp photometric factor"); // "future use" in LM-63-2002: not applied
    in.next("input watts");
    // The angles and the table must all be in the file before anything is allocated for them.
    in.expectAnglesAndTable(uint64_t(nV), uint64_t(nH));
    int vLine = in.line();
    readAngles(in, path, nV, "vertical angle", p.verticalDeg);
    int hLine = in.line();
    readAngles(in, path, nH, "horizontal angle", p.horizontalDeg);
    checkRanges(p, vLine, hLine);
    p.candelaScale = multiplier * ballast;
    p.candela.resize(size_t(nV) * nH);
    for (size_t k = 0; k < p.candela.size(); ++k) {
        double c = in.next("candela value " + std::to_string(k + 1) + " of " + std::to_string(p.candela.size()));
        if (c < 0.0) throwUserError(path, in.previousLine(), "negative candela value");
        p.candela[k] = c * p.candelaScale;
        // A fuzzing finding: a ballast factor of 1e89 gave finite doubles and Inf in the float GPU table.
        if (p.candela[k] > limits::kMaxIesCandela)
            throwUserError(path, in.previousLine(), "candela value x multiplier x ballast factor = " +
                                                        std::to_string(p.candela[k]) + " cd, more than the maximum " +
                                                        std::to_string(limits::kMaxIesCandela));
        p.maxCandela = std::max(p.maxCandela, p.candela[k]);
    }
    if (in.remaining() > 0)
        throwUserError(path, in.line(), std::to_string(in.remaining()) +
                                            " numbers after the candela values: the angle counts on line " +
                                            std::to_string(countLine) + " do not match the data");
    return p;
}

IesProfile loadIes(const std::filesystem::path& path) {
    TextFile file = readTextFile(path);
    return parseIes(file.lines, file.path);
}

double IesProfile::candelaAt(double vDeg, double hDeg) const {
    // Fold the horizontal angle into the measured range by the file's symmetry.
    const double h0 = horizontalDeg.front(), h1 = horizontalDeg.back();
    double h = hDeg;
    if (type == IesPhotometricType::C) {
        h = std::fmod(h, 360.0);
        if (h < 0.0) h += 360.0;
        if (h0 == 0.0 && h1 == 0.0) {
            h = 0.0;
        } else if (h0 == 0.0 && h1 == 90.0) {
            if (h > 180.0) h = 360.0 - h;
            if (h > 90.0) h = 180.0 - h;
        } else if (h0 == 0.0 && h1 == 180.0) {
            if (h > 180.0) h = 360.0 - h;
        } else if (h0 == 90.0 && h1 == 270.0) {
            if (h < 90.0) h = 180.0 - h;
            else if (h > 270.0) h = 540.0 - h;
        }
    } else {
        if (h0 == 0.0 && h1 == 0.0) h = 0.0;
        else if (h0 == 0.0) h = std::abs(h);
    }
    double v = vDeg;
    if (type == IesPhotometricType::B && verticalDeg.front() == 0.0) v = std::abs(v);
    size_t iv, ih;
    double wv, wh;
    if (!locate(verticalDeg, v, iv, wv)) return 0.0;
    if (!locate(horizontalDeg, h, ih, wh)) return 0.0;
    const size_t nV = verticalDeg.size();
    auto at = [&](size_t hi, size_t vi) { return candela[hi * nV + vi]; };
    size_t iv1 = nV > 1 ? iv + 1 : iv;
    size_t ih1 = horizontalDeg.size() > 1 ? ih + 1 : ih;
    double c0 = at(ih, iv) * (1.0 - wv) + at(ih, iv1) * wv;
    double c1 = at(ih1, iv) * (1.0 - wv) + at(ih1, iv1) * wv;
    return c0 * (1.0 - wh) + c1 * wh;
}

double IesProfile::candelaInDirection(const glm::dvec3& d) const {
    constexpr double kDeg = 180.0 / 3.14159265358979323846;
    double len = std::sqrt(d.x * d.x + d.y * d.y + d.z * d.z);
    if (len == 0.0) return 0.0;
    if (type == IesPhotometricType::C) {
        double v = std::acos(std::clamp(-d.z / len, -1.0, 1.0)) * kDeg;
        double h = std::atan2(d.y, d.x) * kDeg;
        return candelaAt(v, h < 0.0 ? h + 360.0 : h);
    }
    double v = std::asin(std::clamp(d.y / len, -1.0, 1.0)) * kDeg;
    double h = std::atan2(d.x, -d.z) * kDeg;
    return candelaAt(v, h);
}

IesTable makeIesTable(const IesProfile& profile, int verticalCount, int horizontalCount) {
    constexpr double kRad = 3.14159265358979323846 / 180.0;
    IesTable t;
    bool axial = profile.type == IesPhotometricType::C && profile.horizontalDeg.size() == 1;
    t.verticalCount = std::max(verticalCount, 2);
    t.horizontalCount = axial ? 1 : std::max(horizontalCount, 2);
    t.candela.resize(size_t(t.verticalCount) * t.horizontalCount);
    for (int j = 0; j < t.horizontalCount; ++j) {
        double h = t.horizontalCount == 1 ? 0.0 : 360.0 * j / (t.horizontalCount - 1);
        for (int i = 0; i < t.verticalCount; ++i) {
            double v = 180.0 * i / (t.verticalCount - 1);
            double value;
            if (profile.type == IesPhotometricType::C) {
                value = profile.candelaAt(v, h);
            } else {
                glm::dvec3 d(std::sin(v * kRad) * std::cos(h * kRad), std::sin(v * kRad) * std::sin(h * kRad),
                             -std::cos(v * kRad));
                value = profile.candelaInDirection(d);
            }
            t.candela[size_t(j) * t.verticalCount + i] = float(value);
            t.maxCandela = std::max(t.maxCandela, float(value));
        }
    }
    return t;
}

} // namespace fl::scene
