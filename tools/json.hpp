// SPDX-License-Identifier: Apache-2.0
// A minimal streaming JSON writer for `kdtrav bench --json`: objects, arrays, strings,
// numbers (non-finite numbers become null), booleans; indented two spaces.
#pragma once
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <ostream>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace kdtrav::tool {

class JsonWriter {
public:
    explicit JsonWriter(std::ostream& out) : out_(out) {}
    ~JsonWriter() { out_ << "\n"; }

    JsonWriter& begin_object() { return open('{'); }
    JsonWriter& end_object() { return close('}'); }
    JsonWriter& begin_array() { return open('['); }
    JsonWriter& end_array() { return close(']'); }

    JsonWriter& key(std::string_view k) {
        separate();
        string(k);
        out_ << ": ";
        after_key_ = true;
        return *this;
    }
    JsonWriter& value(std::string_view s) {
        separate();
        string(s);
        return *this;
    }
    JsonWriter& value(const char* s) { return value(std::string_view(s)); }
    JsonWriter& value(bool b) {
        separate();
        out_ << (b ? "true" : "false");
        return *this;
    }
    JsonWriter& value(std::uint64_t n) {
        separate();
        out_ << n;
        return *this;
    }
    JsonWriter& value(double d) {
        separate();
        if (!std::isfinite(d)) {
            out_ << "null";
        } else {
            char buffer[32];
            std::snprintf(buffer, sizeof buffer, "%.6g", d);
            out_ << buffer;
        }
        return *this;
    }
    template <class T>
    JsonWriter& field(std::string_view k, T v) {
        key(k);
        if constexpr (std::is_same_v<T, bool> || std::is_floating_point_v<T>)
            return value(v);
        else if constexpr (std::is_integral_v<T>)
            return value(static_cast<std::uint64_t>(v));
        else
            return value(std::string_view(v));
    }

private:
    JsonWriter& open(char c) {
        separate();
        out_ << c;
        first_.push_back(true);
        return *this;
    }
    JsonWriter& close(char c) {
        const bool empty = first_.back();
        first_.pop_back();
        if (!empty) newline();
        out_ << c;
        return *this;
    }
    // Before a value or key: a comma unless first in its container, then a new line;
    // nothing right after a key.
    void separate() {
        if (after_key_) {
            after_key_ = false;
            return;
        }
        if (first_.empty()) return;
        if (!first_.back()) out_ << ",";
        first_.back() = false;
        newline();
    }
    void newline() { out_ << "\n" << std::string(2 * first_.size(), ' '); }
    void string(std::string_view s) {
        out_ << '"';
        for (char ch : s) {
            const unsigned char c = static_cast<unsigned char>(ch);
            if (c == '"' || c == '\\') {
                out_ << '\\' << ch;
            } else if (c < 0x20) {
                char buffer[8];
                std::snprintf(buffer, sizeof buffer, "\\u%04x", c);
                out_ << buffer;
            } else {
                out_ << ch;
            }
        }
        out_ << '"';
    }

    std::ostream& out_;
    std::vector<bool> first_;
    bool after_key_ = false;
};

}  // namespace kdtrav::tool
