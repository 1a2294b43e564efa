#include "elf_exports.h"

#include <elf.h>

#include <algorithm>
#include <cstring>
#include <fstream>
#include <iterator>

namespace mirage {

namespace {

// Reads a T at `offset` of `data`; false when it does not fit (a truncated or corrupt file).
template <class T> bool read_at(const std::string& data, uint64_t offset, T& out) {
    if (offset > data.size() || data.size() - offset < sizeof(T)) return false;
    std::memcpy(&out, data.data() + offset, sizeof(T));
    return true;
}

}  // namespace

bool elf_exported_functions(const std::string& path, std::vector<std::string>& names, std::string& error) {
    std::ifstream in(path, std::ios::binary);
    if (!in) {
        error = "cannot open '" + path + "'";
        return false;
    }
    const std::string data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    Elf64_Ehdr eh;
    if (!read_at(data, 0, eh) || std::memcmp(eh.e_ident, ELFMAG, SELFMAG) != 0 || eh.e_ident[EI_CLASS] != ELFCLASS64 ||
        eh.e_ident[EI_DATA] != ELFDATA2LSB) {
        error = "'" + path + "' is not a 64-bit little-endian ELF file";
        return false;
    }
    if (eh.e_shentsize != sizeof(Elf64_Shdr)) {
        error = "'" + path + "' has an unexpected section header size";
        return false;
    }
    for (uint16_t i = 0; i < eh.e_shnum; ++i) {
        Elf64_Shdr sh;
        if (!read_at(data, eh.e_shoff + uint64_t(i) * sizeof(Elf64_Shdr), sh)) break;
        if (sh.sh_type != SHT_DYNSYM) continue;
        Elf64_Shdr strtab;
        if (!read_at(data, eh.e_shoff + uint64_t(sh.sh_link) * sizeof(Elf64_Shdr), strtab)) break;
        const uint64_t count = sh.sh_entsize ? sh.sh_size / sh.sh_entsize : 0;
        for (uint64_t k = 1; k < count; ++k) {
            Elf64_Sym sym;
            if (!read_at(data, sh.sh_offset + k * sizeof(Elf64_Sym), sym)) break;
            const unsigned bind = ELF64_ST_BIND(sym.st_info), type = ELF64_ST_TYPE(sym.st_info);
            const unsigned visibility = ELF64_ST_VISIBILITY(sym.st_other);
            if (sym.st_shndx == SHN_UNDEF || type != STT_FUNC || (bind != STB_GLOBAL && bind != STB_WEAK) ||
                (visibility != STV_DEFAULT && visibility != STV_PROTECTED))
                continue;
            if (sym.st_name >= strtab.sh_size) continue;
            const uint64_t at = strtab.sh_offset + sym.st_name;
            if (at >= data.size()) continue;
            const char* s = data.data() + at;
            names.emplace_back(s, strnlen(s, data.size() - at));
        }
        std::sort(names.begin(), names.end());
        names.erase(std::unique(names.begin(), names.end()), names.end());
        return true;
    }
    error = "'" + path + "' has no dynamic symbol table (not a shared object?)";
    return false;
}

}  // namespace mirage
