#pragma once
// A strict reader of JSON (RFC 8259) for the tests of photon-check's --json output: it accepts
// exactly the grammar (objects, arrays, strings with the escapes, numbers, true, false, null)
// and throws std::runtime_error naming the offset of anything else, so a test that reads the
// output also checks that it is JSON. \u escapes are kept only for ASCII (enough for the report).
#include <cctype>
#include <cstddef>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <utility>
#include <variant>
#include <vector>

namespace photon::test {

/// One JSON value.
struct json {
    using array = std::vector<json>;
    using object = std::vector<std::pair<std::string, json>>;
    std::variant<std::nullptr_t, bool, double, std::string, array, object> value;

    [[nodiscard]] bool is_null() const { return std::holds_alternative<std::nullptr_t>(value); }
    [[nodiscard]] bool boolean() const { return std::get<bool>(value); }
    [[nodiscard]] double number() const { return std::get<double>(value); }
    [[nodiscard]] const std::string& string() const { return std::get<std::string>(value); }
    [[nodiscard]] const array& items() const { return std::get<array>(value); }
    [[nodiscard]] const object& members() const { return std::get<object>(value); }
    /// The member named `key` of an object; throws when there is none.
    [[nodiscard]] const json& operator[](const std::string& key) const {
        for (const auto& [k, v] : members())
            if (k == key) return v;
        throw std::runtime_error("no member '" + key + "'");
    }
    [[nodiscard]] bool has(const std::string& key) const {
        for (const auto& [k, v] : members())
            if (k == key) return true;
        return false;
    }
};

namespace detail {

class json_reader {
public:
    explicit json_reader(const std::string& text) : s_(text) {}

    json document() {
        json v = value();
        space();
        if (i_ != s_.size()) fail("text after the value");
        return v;
    }

private:
    [[noreturn]] void fail(const std::string& what) const {
        throw std::runtime_error("JSON offset " + std::to_string(i_) + ": " + what);
    }
    void space() {
        while (i_ < s_.size() && (s_[i_] == ' ' || s_[i_] == '\t' || s_[i_] == '\n' || s_[i_] == '\r')) ++i_;
    }
    bool take(char c) {
        space();
        if (i_ < s_.size() && s_[i_] == c) {
            ++i_;
            return true;
        }
        return false;
    }
    void expect(char c) {
        if (!take(c)) fail(std::string("expected '") + c + "'");
    }
    void word(const char* w) {
        for (const char* p = w; *p; ++p, ++i_)
            if (i_ >= s_.size() || s_[i_] != *p) fail(std::string("expected ") + w);
    }
    json value() {
        space();
        if (i_ >= s_.size()) fail("unexpected end");
        const char c = s_[i_];
        if (c == '{') return object();
        if (c == '[') return array();
        if (c == '"') return json{string()};
        if (c == 't') {
            word("true");
            return json{true};
        }
        if (c == 'f') {
            word("false");
            return json{false};
        }
        if (c == 'n') {
            word("null");
            return json{nullptr};
        }
        return json{number()};
    }
    json object() {
        expect('{');
        json::object members;
        if (take('}')) return json{members};
        do {
            space();
            std::string key = string();
            expect(':');
            members.emplace_back(std::move(key), value());
        } while (take(','));
        expect('}');
        return json{members};
    }
    json array() {
        expect('[');
        json::array items;
        if (take(']')) return json{items};
        do items.push_back(value());
        while (take(','));
        expect(']');
        return json{items};
    }
    std::string string() {
        if (i_ >= s_.size() || s_[i_] != '"') fail("expected a string");
        ++i_;
        std::string out;
        while (true) {
            if (i_ >= s_.size()) fail("unterminated string");
            const char c = s_[i_++];
            if (c == '"') return out;
            if (static_cast<unsigned char>(c) < 0x20) fail("control character in a string");
            if (c != '\\') {
                out += c;
                continue;
            }
            if (i_ >= s_.size()) fail("unterminated escape");
            const char e = s_[i_++];
            switch (e) {
            case '"': case '\\': case '/': out += e; break;
            case 'b': out += '\b'; break;
            case 'f': out += '\f'; break;
            case 'n': out += '\n'; break;
            case 'r': out += '\r'; break;
            case 't': out += '\t'; break;
            case 'u': {
                if (i_ + 4 > s_.size()) fail("short \\u escape");
                for (std::size_t k = 0; k < 4; ++k)
                    if (!std::isxdigit(static_cast<unsigned char>(s_[i_ + k]))) fail("bad \\u escape");
                const long code = std::strtol(s_.substr(i_, 4).c_str(), nullptr, 16);
                i_ += 4;
                out += code < 0x80 ? static_cast<char>(code) : '?';
                break;
            }
            default: fail("bad escape");
            }
        }
    }
    double number() {
        // -? (0 | [1-9][0-9]*) (. [0-9]+)? ([eE] [+-]? [0-9]+)?
        const std::size_t start = i_;
        const auto digits = [&] {
            const std::size_t from = i_;
            while (i_ < s_.size() && std::isdigit(static_cast<unsigned char>(s_[i_]))) ++i_;
            if (i_ == from) fail("expected a digit");
        };
        if (i_ < s_.size() && s_[i_] == '-') ++i_;
        if (i_ < s_.size() && s_[i_] == '0') ++i_;
        else digits();
        if (i_ < s_.size() && s_[i_] == '.') {
            ++i_;
            digits();
        }
        if (i_ < s_.size() && (s_[i_] == 'e' || s_[i_] == 'E')) {
            ++i_;
            if (i_ < s_.size() && (s_[i_] == '+' || s_[i_] == '-')) ++i_;
            digits();
        }
        return std::strtod(s_.substr(start, i_ - start).c_str(), nullptr);
    }

    const std::string& s_;
    std::size_t i_ = 0;
};

} // namespace detail

/// Parses a JSON text; throws std::runtime_error at the first offset that is not JSON.
[[nodiscard]] inline json parse_json(const std::string& text) { return detail::json_reader(text).document(); }

} // namespace photon::test
