// SPDX-License-Identifier: Apache-2.0
// Aligned text tables and number formatting for the tool's reports.
#pragma once
#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

namespace kdtrav::tool {

class Table {
public:
    // No headers: a "field  value" listing, every column left-aligned.
    explicit Table(std::vector<std::string> headers = {}) : headers_(std::move(headers)) {}
    void add_row(std::vector<std::string> cells) { rows_.push_back(std::move(cells)); }
    // With headers: the first column left-aligned, the others right-aligned (numbers).
    void print(std::ostream& out, int indent = 0) const;

private:
    std::vector<std::string> headers_;
    std::vector<std::vector<std::string>> rows_;
};

std::string fixed(double value, int digits);
std::string count(std::uint64_t value);  // digits grouped by thousands: 1,234,567
std::string byte_size(double bytes);     // "812 B", "3.41 MiB"

}  // namespace kdtrav::tool
