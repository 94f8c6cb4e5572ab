// SPDX-License-Identifier: Apache-2.0
// A progress bar on stderr, shown only when stderr is a terminal (CI logs stay clean).
#pragma once
#include <chrono>
#include <string>

namespace kdtrav::support {

class Progress {
public:
    explicit Progress(std::string label);
    ~Progress();                   // finishes the line
    void update(double fraction);  // 0..1; redraws at most ~20 times a second

    // Adapter for kdtrav::BuildConfig::progress (context = Progress*).
    static void callback(void* context, float fraction);

private:
    std::string label_;
    bool enabled_;
    std::chrono::steady_clock::time_point last_;
    int last_percent_ = -1;
};

}  // namespace kdtrav::support
