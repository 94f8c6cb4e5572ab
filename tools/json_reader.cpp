// SPDX-License-Identifier: Apache-2.0
#include "json_reader.hpp"

#include <algorithm>
#include <set>

namespace kdtrav::tool {
namespace {

class Parser {
public:
    explicit Parser(std::string_view text) : text_(text) {}

    JsonValue document() {
        skip_space();
        JsonValue v = value(0);
        skip_space();
        if (pos_ != text_.size()) fail("unexpected text after the end of the document");
        return v;
    }

private:
    [[noreturn]] void fail(const std::string& what) const { throw JsonError(what, pos_, pos_ >= text_.size()); }
    [[noreturn]] void fail_here(const std::string& expected) const {
        if (pos_ >= text_.size()) fail("the text ends before the document does (expected " + expected + ")");
        const unsigned char c = static_cast<unsigned char>(text_[pos_]);
        std::string seen =
            c >= 0x20 && c < 0x7f ? "'" + std::string(1, static_cast<char>(c)) + "'" : "byte " + std::to_string(c);
        fail("expected " + expected + ", found " + seen);
    }
    bool at_end() const { return pos_ >= text_.size(); }
    char peek() const { return text_[pos_]; }
    void skip_space() {
        while (!at_end() && (peek() == ' ' || peek() == '\t' || peek() == '\n' || peek() == '\r')) ++pos_;
    }
    void expect(char c, const char* what) {
        if (at_end() || peek() != c) fail_here(what);
        ++pos_;
    }
    void literal(std::string_view word) {
        for (const char c : word) {
            if (at_end() || peek() != c) fail_here(quoted(word));
            ++pos_;
        }
    }
    static std::string quoted(std::string_view word) {
        std::string q(1, '\'');
        q.append(word);
        q += '\'';
        return q;
    }

    JsonValue value(std::size_t depth) {
        if (at_end()) fail_here("a value");
        JsonValue v;
        v.at = pos_;
        switch (peek()) {
            case '{': object(v, depth + 1); break;
            case '[': array(v, depth + 1); break;
            case '"':
                v.kind = JsonValue::Kind::string;
                v.text = string();
                break;
            case 't':
                literal("true");
                v.kind = JsonValue::Kind::boolean;
                v.boolean = true;
                break;
            case 'f':
                literal("false");
                v.kind = JsonValue::Kind::boolean;
                break;
            case 'n': literal("null"); break;
            default: v.kind = JsonValue::Kind::number; v.text = number();
        }
        return v;
    }

    void nest(std::size_t depth) const {
        if (depth > kJsonMaxDepth) fail("nested deeper than " + std::to_string(kJsonMaxDepth) + " levels");
    }

    void object(JsonValue& v, std::size_t depth) {
        nest(depth);
        v.kind = JsonValue::Kind::object;
        ++pos_;  // '{'
        skip_space();
        if (!at_end() && peek() == '}') {
            ++pos_;
            return;
        }
        std::set<std::string> keys;
        for (;;) {
            skip_space();
            const std::size_t key_at = pos_;
            if (at_end() || peek() != '"') fail_here("a key (a string)");
            std::string key = string();
            if (!keys.insert(key).second) {
                pos_ = key_at;
                fail("duplicate key \"" + key + "\"");
            }
            skip_space();
            expect(':', "':'");
            skip_space();
            JsonValue member = value(depth);
            v.keys.push_back(std::move(key));
            v.items.push_back(std::move(member));
            skip_space();
            if (!at_end() && peek() == ',') {
                ++pos_;
                continue;
            }
            expect('}', "',' or '}'");
            return;
        }
    }

    void array(JsonValue& v, std::size_t depth) {
        nest(depth);
        v.kind = JsonValue::Kind::array;
        ++pos_;  // '['
        skip_space();
        if (!at_end() && peek() == ']') {
            ++pos_;
            return;
        }
        for (;;) {
            skip_space();
            v.items.push_back(value(depth));
            skip_space();
            if (!at_end() && peek() == ',') {
                ++pos_;
                continue;
            }
            expect(']', "',' or ']'");
            return;
        }
    }

    // The RFC's number grammar; the literal is kept, converted by whoever asks for it.
    std::string number() {
        const std::size_t start = pos_;
        const auto digits = [&] {
            const std::size_t from = pos_;
            while (!at_end() && peek() >= '0' && peek() <= '9') ++pos_;
            return pos_ - from;
        };
        if (!at_end() && peek() == '-') ++pos_;
        if (!at_end() && peek() == '0')
            ++pos_;
        else if (digits() == 0)
            fail_here("a value");
        if (!at_end() && peek() == '.') {
            ++pos_;
            if (digits() == 0) fail_here("a digit");
        }
        if (!at_end() && (peek() == 'e' || peek() == 'E')) {
            ++pos_;
            if (!at_end() && (peek() == '+' || peek() == '-')) ++pos_;
            if (digits() == 0) fail_here("a digit");
        }
        return std::string(text_.substr(start, pos_ - start));
    }

    unsigned hex4() {
        unsigned code = 0;
        for (int k = 0; k < 4; ++k) {
            if (at_end()) fail_here("a hex digit");
            const char c = peek();
            const int d = c >= '0' && c <= '9'   ? c - '0'
                          : c >= 'a' && c <= 'f' ? c - 'a' + 10
                          : c >= 'A' && c <= 'F' ? c - 'A' + 10
                                                 : -1;
            if (d < 0) fail_here("a hex digit");
            code = code * 16 + static_cast<unsigned>(d);
            ++pos_;
        }
        return code;
    }

    static void append_utf8(std::string& out, unsigned code) {
        if (code < 0x80) {
            out += static_cast<char>(code);
        } else if (code < 0x800) {
            out += static_cast<char>(0xc0 | (code >> 6));
            out += static_cast<char>(0x80 | (code & 0x3f));
        } else if (code < 0x10000) {
            out += static_cast<char>(0xe0 | (code >> 12));
            out += static_cast<char>(0x80 | ((code >> 6) & 0x3f));
            out += static_cast<char>(0x80 | (code & 0x3f));
        } else {
            out += static_cast<char>(0xf0 | (code >> 18));
            out += static_cast<char>(0x80 | ((code >> 12) & 0x3f));
            out += static_cast<char>(0x80 | ((code >> 6) & 0x3f));
            out += static_cast<char>(0x80 | (code & 0x3f));
        }
    }

    // A \u escape, with a surrogate pair read as one code point; a lone surrogate is an error.
    void unicode_escape(std::string& out) {
        const std::size_t at = pos_;
        unsigned code = hex4();
        if (code >= 0xdc00 && code <= 0xdfff) {
            pos_ = at;
            fail("a lone low surrogate in a \\u escape");
        }
        if (code >= 0xd800 && code <= 0xdbff) {
            if (at_end() || peek() != '\\') fail_here("the low surrogate of a \\u pair");
            ++pos_;
            expect('u', "'u'");
            const unsigned low = hex4();
            if (low < 0xdc00 || low > 0xdfff) {
                pos_ = at;
                fail("a high surrogate without its low surrogate in a \\u escape");
            }
            code = 0x10000 + ((code - 0xd800) << 10) + (low - 0xdc00);
        }
        append_utf8(out, code);
    }

    std::string string() {
        ++pos_;  // '"'
        std::string out;
        for (;;) {
            if (at_end()) fail_here("the end of the string ('\"')");
            const unsigned char c = static_cast<unsigned char>(peek());
            if (c == '"') {
                ++pos_;
                return out;
            }
            if (c < 0x20) fail_here("a string character (control characters must be escaped)");
            ++pos_;
            if (c != '\\') {
                out += static_cast<char>(c);
                continue;
            }
            if (at_end()) fail_here("an escape character");
            const char e = peek();
            ++pos_;
            switch (e) {
                case '"': out += '"'; break;
                case '\\': out += '\\'; break;
                case '/': out += '/'; break;
                case 'b': out += '\b'; break;
                case 'f': out += '\f'; break;
                case 'n': out += '\n'; break;
                case 'r': out += '\r'; break;
                case 't': out += '\t'; break;
                case 'u': unicode_escape(out); break;
                default: --pos_; fail_here("an escape character (one of \"\\/bfnrtu)");
            }
        }
    }

    std::string_view text_;
    std::size_t pos_ = 0;
};

}  // namespace

const JsonValue* JsonValue::find(std::string_view key) const {
    if (kind != Kind::object) return nullptr;
    for (std::size_t i = 0; i < keys.size(); ++i)
        if (keys[i] == key) return &items[i];
    return nullptr;
}

JsonValue parse_json(std::string_view text) { return Parser(text).document(); }

std::string json_position(std::string_view text, std::size_t byte) {
    byte = std::min(byte, text.size());
    std::size_t line = 1, column = 1;
    for (std::size_t i = 0; i < byte; ++i) {
        if (text[i] == '\n') {
            ++line;
            column = 1;
        } else {
            ++column;
        }
    }
    return "line " + std::to_string(line) + ", column " + std::to_string(column);
}

}  // namespace kdtrav::tool
