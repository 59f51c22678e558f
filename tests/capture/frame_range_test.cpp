// The split of a capture into the parts of a render farm: written-out splits, and for many sizes every frame
// in exactly one part, in order, with sizes at most one frame apart.
#include "capture/frame_range.h"
#include "core/error.h"

#include <gtest/gtest.h>

#include <vector>

namespace fl {
namespace {

std::vector<std::pair<int, int>> split(FrameRange all, int parts) {
    std::vector<std::pair<int, int>> ranges;
    for (int i = 0; i < parts; ++i) {
        FrameRange r = splitFrames(all, i, parts);
        ranges.emplace_back(r.first, r.last);
    }
    return ranges;
}

TEST(FrameRange, WrittenOutSplits) {
    using R = std::vector<std::pair<int, int>>;
    EXPECT_EQ(split({0, 11}, 4), (R{{0, 2}, {3, 5}, {6, 8}, {9, 11}}));
    EXPECT_EQ(split({0, 11}, 1), (R{{0, 11}}));
    EXPECT_EQ(split({0, 9}, 4), (R{{0, 2}, {3, 5}, {6, 7}, {8, 9}}));
    EXPECT_EQ(split({4, 6}, 5), (R{{4, 4}, {5, 5}, {6, 6}, {7, 6}, {7, 6}}));
    EXPECT_TRUE(splitFrames({4, 6}, 4, 5).empty());
    EXPECT_EQ(splitFrames({4, 6}, 4, 5).count(), 0);
}

TEST(FrameRange, EveryFrameInExactlyOnePart) {
    for (int first : {0, 7})
        for (int frames = 1; frames <= 40; ++frames)
            for (int parts = 1; parts <= 12; ++parts) {
                std::vector<int> hits(size_t(frames), 0);
                int next = first, smallest = frames, largest = 0;
                for (int i = 0; i < parts; ++i) {
                    FrameRange r = splitFrames({first, first + frames - 1}, i, parts);
                    smallest = std::min(smallest, r.count());
                    largest = std::max(largest, r.count());
                    if (r.empty())
                        continue;
                    ASSERT_EQ(r.first, next) << frames << " frames, part " << i << "/" << parts;
                    next = r.last + 1;
                    for (int f = r.first; f <= r.last; ++f)
                        ++hits[size_t(f - first)];
                }
                EXPECT_EQ(next, first + frames);
                EXPECT_LE(largest - smallest, 1) << frames << " frames in " << parts;
                for (int h : hits)
                    ASSERT_EQ(h, 1) << frames << " frames in " << parts;
            }
}

TEST(FrameRange, Parsing) {
    FrameRange all = parseFrameRange("", 12);
    EXPECT_EQ(all.first, 0);
    EXPECT_EQ(all.last, 11);
    FrameRange some = parseFrameRange("3-5", 12);
    EXPECT_EQ(some.first, 3);
    EXPECT_EQ(some.last, 5);
    for (const char* bad : {"5-3", "0-12", "-1-2", "3", "a-b", "1-2-3"})
        EXPECT_THROW(parseFrameRange(bad, 12), UserError) << bad;
    int part = -1, parts = -1;
    parsePart("3/4", part, parts);
    EXPECT_EQ(part, 3);
    EXPECT_EQ(parts, 4);
    for (const char* bad : {"4/4", "-1/4", "0/0", "1", "1/", "/2", "x/2", "1/2/3"})
        EXPECT_THROW(parsePart(bad, part, parts), UserError) << bad;
}

} // namespace
} // namespace fl
