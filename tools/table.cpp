// SPDX-License-Identifier: Apache-2.0
#include "table.hpp"

#include <algorithm>
#include <cstdio>
#include <ostream>

namespace kdtrav::tool {

void Table::print(std::ostream& out, int indent) const {
    std::vector<std::size_t> width(headers_.size(), 0);
    const auto measure = [&](const std::vector<std::string>& row) {
        if (width.size() < row.size()) width.resize(row.size(), 0);
        for (std::size_t i = 0; i < row.size(); ++i) width[i] = std::max(width[i], row[i].size());
    };
    measure(headers_);
    for (const auto& row : rows_) measure(row);
    const auto line = [&](const std::vector<std::string>& row) {
        std::string text(static_cast<std::size_t>(indent), ' ');
        for (std::size_t i = 0; i < row.size(); ++i) {
            const std::string pad(width[i] - row[i].size(), ' ');
            const bool left = i == 0 || headers_.empty();
            text += (i == 0 ? "" : "  ") + (left ? row[i] + pad : pad + row[i]);
        }
        while (!text.empty() && text.back() == ' ') text.pop_back();
        out << text << "\n";
    };
    if (!headers_.empty()) {
        line(headers_);
        std::size_t total = 0;
        for (std::size_t w : width) total += w + 2;
        out << std::string(static_cast<std::size_t>(indent), ' ') << std::string(total - 2, '-') << "\n";
    }
    for (const auto& row : rows_) line(row);
}

std::string fixed(double value, int digits) {
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, "%.*f", digits, value);
    return buffer;
}

std::string count(std::uint64_t value) {
    std::string digits = std::to_string(value), out;
    for (std::size_t i = 0; i < digits.size(); ++i) {
        if (i > 0 && (digits.size() - i) % 3 == 0) out += ',';
        out += digits[i];
    }
    return out;
}

std::string byte_size(double bytes) {
    const char* units[] = {"B", "KiB", "MiB", "GiB", "TiB"};
    int unit = 0;
    while (bytes >= 1024.0 && unit < 4) {
        bytes /= 1024.0;
        ++unit;
    }
    return unit == 0 ? fixed(bytes, 0) + " B" : fixed(bytes, 2) + " " + units[unit];
}

}  // namespace kdtrav::tool
