// The functions a shared object exports: the defined global and weak FUNC symbols of its dynamic
// symbol table (.dynsym), read from the ELF file itself, so that mirage-shaderinfo can list
// entry points (`foo_version`, ...) no declaration names. 64-bit little-endian ELF only.
#pragma once
#include <string>
#include <vector>

namespace mirage {

// False (with `error` saying why) if the file is unreadable or not a 64-bit ELF shared object.
bool elf_exported_functions(const std::string& path, std::vector<std::string>& names, std::string& error);

}  // namespace mirage
