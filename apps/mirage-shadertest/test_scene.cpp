#include "test_scene.h"

#include <algorithm>
#include <filesystem>

#include "engine/core/diagnostics.h"
#include "engine/core/install_layout.h"
#include "engine/scene/database.h"
#include "parser/reader.h"

namespace mirage {

namespace fs = std::filesystem;

namespace {

std::string mi_quoted(const std::string& s) {
    std::string o = "\"";
    for (char c : s) {
        if (c == '"' || c == '\\') o += '\\';
        o += c;
    }
    return o + "\"";
}

bool file_exists(const fs::path& p) {
    std::error_code ec;
    return fs::is_regular_file(p, ec);
}

// The rig's lights, or the light under test.
const char* kRigLights[] = {"testkit_key_i", "testkit_fill_i", "testkit_rim_i"};

}  // namespace

int make_test_scene(const TestSceneOptions& o, std::string& scene, std::string& error) {
    const fs::path rig = fs::path(o.testkit_dir) / "rig.mi", stage = fs::path(o.testkit_dir) / "stage.mi";
    if (!file_exists(rig) || !file_exists(stage)) {
        error = "the standard scene is missing: no " + rig.string() + " or " + stage.string();
        return 2;
    }
    std::string library, declarations;
    if (!o.library.empty()) {
        if (!file_exists(o.library)) {
            error = "no shader library '" + o.library + "'";
            return 2;
        }
        library = fs::absolute(o.library).lexically_normal().string();
        declarations = o.declarations;
        if (declarations.empty()) {
            const fs::path dir = fs::path(library).parent_path(), name = fs::path(library).stem().string() + ".mi";
            for (const fs::path& c : {dir / name, dir / ".." / ".." / ".." / "share" / "mirage" / "include" / name})
                if (file_exists(c)) {
                    declarations = c.lexically_normal().string();
                    break;
                }
            if (declarations.empty()) {
                error = "no declaration file " + name.string() + " beside '" + o.library + "'; give one with -d";
                return 2;
            }
        }
    }
    if (!declarations.empty()) {
        if (!file_exists(declarations)) {
            error = "no declaration file '" + declarations + "'";
            return 2;
        }
        declarations = fs::absolute(declarations).lexically_normal().string();
    }

    // The declarations, read as mirage will read them, to check the shader and its parameters.
    std::string prelude = "link \"base.so\"\n$include <base.mi>\n";
    if (!library.empty()) prelude += "link " + mi_quoted(library) + "\n";
    if (!declarations.empty()) prelude += "$include " + mi_quoted(declarations) + "\n";
    SourceFiles files;
    Diagnostics diags(files);
    Database db;
    ReaderOptions ro;
    ro.builtin_include_dir = builtin_include_dir();
    Reader reader(db, files, diags, ro);
    if (!reader.read_string("mirage-shadertest", prelude)) {
        for (const Diagnostic& d : diags.all()) error += diags.format_head(d) + "\n";
        error = "cannot read the declarations:\n" + error;
        return 1;
    }
    const Declaration* decl = db.declaration(o.shader);
    if (!decl) {
        error = "no declaration of shader \"" + o.shader + "\" in base.mi" + (declarations.empty() ? "" : " or " + declarations);
        return 1;
    }
    std::string kind = o.kind;
    if (kind.empty()) {
        kind = "material";
        for (const char* k : {"material", "texture", "light"})
            if (std::find(decl->apply.begin(), decl->apply.end(), k) != decl->apply.end()) {
                kind = k;
                break;
            }
    }
    if (kind == "texture" && decl->result.type != ParamType::color) {
        error = "shader \"" + o.shader + "\" returns " + param_type_name(decl->result.type) +
                "; a texture under test must return a color";
        return 1;
    }

    std::string params;
    bool lights_given = false;
    for (const std::string& p : o.params) {
        const size_t eq = p.find('=');
        if (eq == std::string::npos || eq == 0) {
            error = "--param '" + p + "': expected NAME=VALUE";
            return 2;
        }
        const std::string name = p.substr(0, eq), value = p.substr(eq + 1);
        const bool declared = std::any_of(decl->params.begin(), decl->params.end(),
                                          [&](const ParamDecl& d) { return d.name == name; });
        if (!declared) {
            error = "--param '" + p + "': shader \"" + o.shader + "\" has no parameter \"" + name + "\"";
            return 1;
        }
        if (name == "lights") lights_given = true;
        // "= x" is a connection: keep the '='; anything else is the value as written.
        params += (params.empty() ? "" : ", ") + mi_quoted(name) + " " + value;
    }
    const bool light_kind = kind == "light";
    std::vector<std::string> lights;
    if (light_kind) lights.push_back("testkit_light_i");
    else lights.assign(std::begin(kRigLights), std::end(kRigLights));
    std::string light_list;
    for (const std::string& l : lights) light_list += (light_list.empty() ? "" : ", ") + mi_quoted(l);
    const bool takes_lights = std::any_of(decl->params.begin(), decl->params.end(), [](const ParamDecl& d) {
        return d.name == "lights" && d.type == ParamType::array && !d.members.empty() &&
               d.members.front().type == ParamType::light;
    });
    if (kind == "material" && takes_lights && !lights_given)
        params += (params.empty() ? "" : ", ") + std::string("\"lights\" [") + light_list + "]";

    scene = "# mirage-shadertest: " + kind + " shader \"" + o.shader + "\" on the standard scene\n" + prelude;
    scene += "$include " + mi_quoted(rig.string()) + "\n\n";
    const std::string call = mi_quoted(o.shader) + " (" + params + ")";
    if (kind == "material") {
        scene += "material \"testkit_material\" " + call + " end material\n";
    } else if (kind == "texture") {
        scene += "shader \"testkit_texture\" " + call + "\n";
        scene += "material \"testkit_material\" \"mib_illum_lambert\" (\"ambience\" 0.1 0.1 0.1, "
                 "\"ambient\" = \"testkit_texture\", \"diffuse\" = \"testkit_texture\", \"mode\" 2) end material\n";
    } else {
        scene += "light \"testkit_light\" " + call + " origin -4 6 5 end light\n";
        scene += "instance \"testkit_light_i\" \"testkit_light\" end instance\n";
        scene += "material \"testkit_material\" \"mib_illum_lambert\" (\"ambience\" 0.05 0.05 0.05, "
                 "\"ambient\" 0.6 0.6 0.6, \"diffuse\" 0.6 0.6 0.6, \"mode\" 2) end material\n";
    }
    scene += "\n$include " + mi_quoted(stage.string()) + "\n\n";
    std::string root = "\"testkit_camera_i\" \"testkit_stage_i\"";
    for (const std::string& l : lights) root += " " + mi_quoted(l);
    scene += "instgroup \"testkit_root\" " + root + " end instgroup\n";
    scene += "render \"testkit_root\" \"testkit_camera_i\" \"testkit_options\"\n";
    return 0;
}

}  // namespace mirage
