#include "core/json_doc.h"

#include "core/error.h"
#include "core/text_file.h"

#include <cmath>
#include <cstdlib>
#include <set>

namespace fl {
namespace {

class Parser {
public:
    Parser(const std::string& text, const std::string& path) : s_(text), path_(path) {}

    JsonValue parseDocument() {
        JsonValue v = parseValue(0);
        skipSpace();
        if (pos_ < s_.size())
            fail("unexpected text after the end of the document");
        return v;
    }

private:
    [[noreturn]] void fail(const std::string& what) { throwUserError(path_, line_, what); }

    void skipSpace() {
        while (pos_ < s_.size()) {
            char c = s_[pos_];
            if (c == '\n')
                ++line_;
            if (c == ' ' || c == '\t' || c == '\r' || c == '\n')
                ++pos_;
            else
                break;
        }
    }

    JsonValue parseValue(int depth) {
        if (depth > 64)
            fail("nested too deeply");
        skipSpace();
        if (pos_ >= s_.size())
            fail("unexpected end of file");
        JsonValue v;
        v.line = line_;
        char c = s_[pos_];
        if (c == '{')
            return parseObject(depth);
        if (c == '[')
            return parseArray(depth);
        if (c == '"') {
            v.type = JsonValue::Type::String;
            v.string = parseString();
            return v;
        }
        if (c == 't' || c == 'f' || c == 'n') {
            for (const char* word : {"true", "false", "null"})
                if (s_.compare(pos_, std::string(word).size(), word) == 0) {
                    pos_ += std::string(word).size();
                    v.type = word[0] == 'n' ? JsonValue::Type::Null : JsonValue::Type::Bool;
                    v.boolean = word[0] == 't';
                    return v;
                }
            fail("unknown word (expected true, false or null)");
        }
        if (c == '-' || (c >= '0' && c <= '9')) {
            size_t start = pos_;
            while (pos_ < s_.size() && (std::isdigit((unsigned char)s_[pos_]) || s_[pos_] == '-' || s_[pos_] == '+' ||
                                        s_[pos_] == '.' || s_[pos_] == 'e' || s_[pos_] == 'E'))
                ++pos_;
            std::string token = s_.substr(start, pos_ - start);
            if (!parseDouble(token, v.number))
                fail("malformed number '" + token + "'");
            v.type = JsonValue::Type::Number;
            return v;
        }
        fail(std::string("unexpected character '") + c + "'");
    }

    std::string parseString() {
        ++pos_; // opening quote
        std::string out;
        while (true) {
            if (pos_ >= s_.size())
                fail("unterminated string");
            char c = s_[pos_++];
            if (c == '"')
                return out;
            if (c == '\n')
                fail("line break inside a string");
            if (c != '\\') {
                out += c;
                continue;
            }
            if (pos_ >= s_.size())
                fail("unterminated string");
            char e = s_[pos_++];
            switch (e) {
            case '"': out += '"'; break;
            case '\\': out += '\\'; break;
            case '/': out += '/'; break;
            case 'b': out += '\b'; break;
            case 'f': out += '\f'; break;
            case 'n': out += '\n'; break;
            case 'r': out += '\r'; break;
            case 't': out += '\t'; break;
            case 'u': {
                unsigned cp = hex4();
                if (cp >= 0xDC00 && cp < 0xE000) fail("\\u escape: a low surrogate without a high one");
                if (cp >= 0xD800 && cp < 0xDC00) { // UTF-16 pair (RFC 8259, section 7)
                    if (s_.compare(pos_, 2, "\\u") != 0) fail("\\u escape: a high surrogate without a low one");
                    pos_ += 2;
                    const unsigned low = hex4();
                    if (low < 0xDC00 || low >= 0xE000) fail("\\u escape: a high surrogate without a low one");
                    cp = 0x10000 + ((cp - 0xD800) << 10) + (low - 0xDC00);
                }
                fl::appendUtf8(out, cp);
                break;
            }
            default: fail(std::string("unknown escape \\") + e);
            }
        }
    }

    // The four hex digits of a \\u escape; anything else is an error (strtoul would stop silently).
    unsigned hex4() {
        if (pos_ + 4 > s_.size()) fail("short \\u escape");
        unsigned cp = 0;
        for (int i = 0; i < 4; ++i) {
            const char h = s_[pos_ + size_t(i)];
            const int digit = h >= '0' && h <= '9' ? h - '0'
                              : h >= 'a' && h <= 'f' ? h - 'a' + 10
                              : h >= 'A' && h <= 'F' ? h - 'A' + 10
                                                     : -1;
            if (digit < 0) fail("\\u escape '" + s_.substr(pos_ - 2, 6) + "': expected four hex digits");
            cp = cp * 16 + unsigned(digit);
        }
        pos_ += 4;
        return cp;
    }


    JsonValue parseArray(int depth) {
        JsonValue v;
        v.type = JsonValue::Type::Array;
        v.line = line_;
        ++pos_;
        skipSpace();
        if (pos_ < s_.size() && s_[pos_] == ']') {
            ++pos_;
            return v;
        }
        while (true) {
            v.items.push_back(parseValue(depth + 1));
            skipSpace();
            if (pos_ >= s_.size())
                fail("unterminated array");
            char c = s_[pos_++];
            if (c == ']')
                return v;
            if (c != ',')
                fail("expected ',' or ']' in an array");
        }
    }

    JsonValue parseObject(int depth) {
        JsonValue v;
        v.type = JsonValue::Type::Object;
        v.line = line_;
        ++pos_;
        skipSpace();
        if (pos_ < s_.size() && s_[pos_] == '}') {
            ++pos_;
            return v;
        }
        std::set<std::string> seen;
        while (true) {
            skipSpace();
            if (pos_ >= s_.size() || s_[pos_] != '"')
                fail("expected a quoted key");
            int keyLine = line_;
            std::string key = parseString();
            if (!seen.insert(key).second)
                throwUserError(path_, keyLine, "duplicate key \"" + key + "\"");
            skipSpace();
            if (pos_ >= s_.size() || s_[pos_] != ':')
                fail("expected ':' after the key \"" + key + "\"");
            ++pos_;
            v.members.push_back(JsonMember{key, parseValue(depth + 1)});
            v.memberLines.push_back(keyLine);
            skipSpace();
            if (pos_ >= s_.size())
                fail("unterminated object");
            char c = s_[pos_++];
            if (c == '}')
                return v;
            if (c != ',')
                fail("expected ',' or '}' in an object");
        }
    }

    const std::string& s_;
    std::string path_;
    size_t pos_ = 0;
    int line_ = 1;
};

} // namespace

const JsonValue* JsonValue::find(const std::string& key) const {
    for (const auto& [k, v] : members)
        if (k == key)
            return &v;
    return nullptr;
}

const char* JsonValue::typeName(Type t) {
    switch (t) {
    case Type::Null: return "null";
    case Type::Bool: return "a boolean";
    case Type::Number: return "a number";
    case Type::String: return "a string";
    case Type::Array: return "an array";
    case Type::Object: return "an object";
    }
    return "?";
}

JsonValue parseJson(const std::string& text, const std::string& path) { return Parser(text, path).parseDocument(); }

JsonValue readJsonFile(const std::string& path) {
    TextFile file = readTextFile(path);
    std::string text;
    for (const std::string& l : file.lines)
        text += l + "\n";
    return parseJson(text, path);
}

} // namespace fl
