#pragma once
// Files written on a thread of their own while the caller goes on (a capture renders its next frame while the
// last one's PNG and EXR are encoded): one write in flight at a time, so the files come out in order and the
// memory held stays one frame's. A failed write's exception is rethrown by the next submit or by finish.

#include <exception>
#include <functional>
#include <thread>

namespace fl {

class BackgroundWriter {
public:
    BackgroundWriter() = default;
    BackgroundWriter(const BackgroundWriter&) = delete;
    BackgroundWriter& operator=(const BackgroundWriter&) = delete;
    // Waits for the write in flight (its error, if any, is dropped: the caller is already leaving on its own).
    ~BackgroundWriter();

    // Waits for the write in flight, rethrowing its error, then starts `write` on the writer's thread.
    void submit(std::function<void()> write);
    // Waits for the write in flight and rethrows its error.
    void finish();

private:
    std::thread thread_;
    std::exception_ptr error_;
};

} // namespace fl
