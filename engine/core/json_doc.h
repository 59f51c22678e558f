#pragma once
// A small JSON reader that keeps the line of every value, so that mistakes in a user's file (capture
// scripts) are reported as "file:line: what". nlohmann::json parses, but forgets where things were.

#include <map>
#include <memory>
#include <string>
#include <vector>

namespace fl {

struct JsonMember;

struct JsonValue {
    enum class Type { Null, Bool, Number, String, Array, Object };
    Type type = Type::Null;
    int line = 0;
    bool boolean = false;
    double number = 0.0;
    std::string string;
    std::vector<JsonValue> items;                              // Array
    // Object, in file order. Not std::pair<std::string, JsonValue>: a pair of the incomplete type inside its
    // own definition does not compile with clang and libstdc++ 12 (the sanitizer and fuzz builds).
    std::vector<JsonMember> members;
    std::vector<int> memberLines;                              // line of each member's key

    bool isNumber() const { return type == Type::Number; }
    bool isString() const { return type == Type::String; }
    bool isArray() const { return type == Type::Array; }
    bool isObject() const { return type == Type::Object; }
    const JsonValue* find(const std::string& key) const;
    static const char* typeName(Type t);
};

struct JsonMember {
    std::string first; // the key
    JsonValue second;
};

// Throws UserError "path:line: what" for malformed JSON (duplicate keys included).
JsonValue parseJson(const std::string& text, const std::string& path);
JsonValue readJsonFile(const std::string& path);

} // namespace fl
