// The capture's background writer: writes run in order, one at a time, beside the caller; a failed write's
// error reaches the caller at the next submit or at finish, once; the destructor waits for the write in flight.
#include "capture/background_writer.h"
#include "core/error.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace fl {
namespace {

TEST(BackgroundWriter, WritesRunInOrderOneAtATime) {
    std::vector<int> order;
    std::atomic<int> running{0};
    bool overlapped = false;
    {
        BackgroundWriter writer;
        for (int i = 0; i < 6; ++i)
            writer.submit([&, i] {
                if (running.fetch_add(1) != 0) overlapped = true;
                std::this_thread::sleep_for(std::chrono::milliseconds(5));
                order.push_back(i);
                running.fetch_sub(1);
            });
        writer.finish();
        EXPECT_EQ(order, (std::vector<int>{0, 1, 2, 3, 4, 5}));
    }
    EXPECT_FALSE(overlapped);
}

TEST(BackgroundWriter, AFailedWriteIsRethrownByTheNextSubmitOnce) {
    BackgroundWriter writer;
    writer.submit([] { throwUserError("frame_0001.exr", 0, "cannot write (No space left on device)"); });
    bool ranAfter = false;
    try {
        writer.submit([&] { ranAfter = true; });
        FAIL() << "the failed write's error was not rethrown";
    } catch (const UserError& e) {
        EXPECT_NE(std::string(e.what()).find("frame_0001.exr"), std::string::npos) << e.what();
    }
    EXPECT_FALSE(ranAfter); // the write after a failure is not started
    EXPECT_NO_THROW(writer.finish()); // rethrown once
    writer.submit([&] { ranAfter = true; });
    writer.finish();
    EXPECT_TRUE(ranAfter);
}

TEST(BackgroundWriter, FinishRethrowsTheLastWritesError) {
    BackgroundWriter writer;
    writer.submit([] { throw std::runtime_error("disk gone"); });
    EXPECT_THROW(writer.finish(), std::runtime_error);
    EXPECT_NO_THROW(writer.finish());
}

TEST(BackgroundWriter, TheDestructorWaitsForTheWriteInFlight) {
    std::atomic<bool> done{false};
    {
        BackgroundWriter writer;
        writer.submit([&] {
            std::this_thread::sleep_for(std::chrono::milliseconds(50));
            done = true;
        });
    }
    EXPECT_TRUE(done);
}

} // namespace
} // namespace fl
