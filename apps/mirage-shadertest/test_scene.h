// The scene mirage-shadertest renders: mirage's standard test stage (share/mirage/testkit:
// rig.mi, stage.mi) around one shader under test.
#pragma once
#include <string>
#include <vector>

namespace mirage {

struct TestSceneOptions {
    std::string shader;                // declared name of the shader under test
    std::string library;               // its library; empty: base.so (always linked)
    std::string declarations;          // its declaration file; empty: <library stem>.mi beside it
    std::string kind;                  // material, texture, light; empty: from the declaration
    std::vector<std::string> params;   // "name=value", value in scene syntax
    std::string testkit_dir;           // the folder of rig.mi and stage.mi
};

// The scene text. Returns 0, or 1 (the shader is not declared, a parameter it does not have, a
// texture that is not a colour) or 2 (a file is missing, a --param is malformed) with `error`.
int make_test_scene(const TestSceneOptions& options, std::string& scene, std::string& error);

}  // namespace mirage
