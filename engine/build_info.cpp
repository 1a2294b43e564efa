#include "build_info.h"

#include <OpenColorIO/OpenColorABI.h>
#include <OpenImageIO/oiioversion.h>
#include <embree3/rtcore_config.h>
#include <oneapi/tbb/version.h>
#include <opensubdiv/version.h>


namespace mirage {

const char* version_string() { return MIRAGE_VERSION_STRING; }

// The versions mirage was compiled against, from the libraries' headers: reading them needs no
// library loaded, so `mirage --version` and `--parse-only` start in milliseconds.
std::string library_versions() {
    std::string s;
    s += "Embree " RTC_VERSION_STRING "\n";
    s += "OpenImageIO " OIIO_VERSION_STRING "\n";
    s += "OpenColorIO " OCIO_VERSION "\n";
    s += "OpenSubdiv " + std::to_string(OPENSUBDIV_VERSION_MAJOR) + "." + std::to_string(OPENSUBDIV_VERSION_MINOR) +
         "." + std::to_string(OPENSUBDIV_VERSION_PATCH) + "\n";
    s += "oneTBB " TBB_VERSION_STRING "\n";
    return s;
}

}  // namespace mirage
