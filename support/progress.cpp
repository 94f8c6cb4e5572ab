// SPDX-License-Identifier: Apache-2.0
#include "progress.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <utility>

namespace kdtrav::support {
namespace {

constexpr int kBarWidth = 30;
// About 20 redraws a second: smooth to the eye, negligible next to a build.
constexpr std::chrono::milliseconds kRedrawInterval{50};

}  // namespace

Progress::Progress(std::string label)
    : label_(std::move(label)), enabled_(isatty(STDERR_FILENO) == 1), last_(std::chrono::steady_clock::now()) {}

Progress::~Progress() {
    // Only a drawn bar leaves a line to finish; an unused Progress prints nothing.
    if (enabled_ && last_percent_ >= 0) std::fputc('\n', stderr);
}

void Progress::update(double fraction) {
    if (!enabled_) return;
    // Clamp, and treat NaN as 0, so a misbehaving caller cannot draw a broken bar.
    const double clamped = fraction >= 0.0 ? (fraction <= 1.0 ? fraction : 1.0) : 0.0;
    const int percent = static_cast<int>(std::floor(clamped * 100.0));
    if (percent == last_percent_) return;
    const auto now = std::chrono::steady_clock::now();
    // The first and the final state are always drawn; those in between are throttled.
    if (last_percent_ >= 0 && percent != 100 && now - last_ < kRedrawInterval) return;
    last_ = now;
    last_percent_ = percent;
    const int filled = percent * kBarWidth / 100;
    std::string line = "\r" + label_ + " [";
    line.append(static_cast<std::size_t>(filled), '#');
    line.append(static_cast<std::size_t>(kBarWidth - filled), ' ');
    line += "] " + std::to_string(percent) + "%";
    std::fputs(line.c_str(), stderr);
    std::fflush(stderr);
}

void Progress::callback(void* context, float fraction) {
    if (context != nullptr) static_cast<Progress*>(context)->update(fraction);
}

}  // namespace kdtrav::support
