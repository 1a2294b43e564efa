// Generic parameter values as the scene file wrote them. Values are read without knowing the
// shader's declaration and bound to it later, so a scene whose declarations are missing still
// reads completely.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "engine/core/source.h"

namespace mirage {

struct Parameter;

enum class ValueKind : uint8_t {
    null,        // `null`
    boolean,     // on/off/true/false
    number,      // one or more numbers: 1 (integer or scalar), 3 (vector/colour), 4, 16 (transform)
    string,      // a quoted name: string, texture, light, material, shader, data ...
    connection,  // = "shader" or = "shader.member": the output of another shader
    interface,   // = interface "param": a phenomenon interface parameter
    array,       // [ v, v, ... ]
    structure,   // { "m" v, ... }
};

struct Value {
    ValueKind kind = ValueKind::null;
    SourceLocation loc;
    bool boolean = false;
    bool all_integers = true;     // number: every literal was written without '.' or exponent
    bool bare = false;            // string: written as a bare keyword (`on`, `box`), not quoted
    std::vector<double> numbers;  // number
    std::string text;             // string; connection: the shader name; interface: the parameter
    std::string member;           // connection: the struct member after '.', once bound
    std::vector<Value> elements;  // array
    std::vector<Parameter> fields;  // structure
};

struct Parameter {
    std::string name;
    SourceLocation loc;
    std::string colorprofile;  // `"p" colorprofile "x" 1 1 1`
    Value value;
};

// A one-number value, as the reader builds them for settings.
inline Value number_value(double x, SourceLocation loc, bool integer) {
    Value v;
    v.kind = ValueKind::number;
    v.loc = loc;
    v.all_integers = integer;
    v.numbers.push_back(x);
    return v;
}

// A shader reference as it appears in a material, light, camera, ... slot: either an anonymous
// call `"decl" (params)` or a reference `= "named shader"`.
struct ShaderCall {
    SourceLocation loc;
    std::string declaration;  // anonymous call: the declared shader's name
    std::string reference;    // reference: the named shader's name (declaration is then empty)
    std::vector<Parameter> params;

    bool is_reference() const { return !reference.empty(); }
};

using ShaderList = std::vector<ShaderCall>;

// A keyword statement kept as written, e.g. `trace depth 2 2 4` as key "trace depth" and three
// number values. Options, framebuffer attributes, shadow-map settings and declaration
// requirements are stored this way; the last setting of a key wins.
struct Setting {
    std::string key;
    std::vector<Value> args;
    SourceLocation loc;
};

// `attribute [override] [const|global] type "name" value` (and user-data style attributes).
struct Attribute {
    std::string name;
    std::string type;
    bool override_ = false;
    SourceLocation loc;
    Value value;
};

}  // namespace mirage
