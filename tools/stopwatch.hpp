// SPDX-License-Identifier: Apache-2.0
// Wall-clock and process CPU time of a call. On a shared machine the wall time of a
// single-threaded run includes time the process waited for a core; the CPU time does
// not, so the bench reports both.
#pragma once
#include <chrono>
#include <ctime>

namespace kdtrav::bench {

struct Seconds {
    double wall = 0.0;
    double cpu = 0.0;  // std::clock(): CPU time of every thread of the process
};

template <class F>
Seconds time_of(F&& f) {
    const auto wall0 = std::chrono::steady_clock::now();
    const std::clock_t cpu0 = std::clock();
    f();
    const std::clock_t cpu1 = std::clock();
    const auto wall1 = std::chrono::steady_clock::now();
    return {std::chrono::duration<double>(wall1 - wall0).count(), static_cast<double>(cpu1 - cpu0) / CLOCKS_PER_SEC};
}

}  // namespace kdtrav::bench
