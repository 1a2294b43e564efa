#include "build_info.h"

#include <OpenColorIO/OpenColorIO.h>
#include <OpenImageIO/imageio.h>
#include <embree3/rtcore.h>
#include <oneapi/tbb/version.h>
#include <opensubdiv/version.h>

#define MIRAGE_STR2(x) #x
#define MIRAGE_STR(x) MIRAGE_STR2(x)

namespace mirage {

const char* version_string() { return MIRAGE_VERSION_STRING; }

std::string library_versions() {
    std::string s;
    s += "Embree " RTC_VERSION_STRING "\n";
    int oiio = OIIO::openimageio_version();
    s += "OpenImageIO " + std::to_string(oiio / 10000) + "." + std::to_string(oiio / 100 % 100) + "." +
         std::to_string(oiio % 100) + "\n";
    s += std::string("OpenColorIO ") + OCIO_NAMESPACE::GetVersion() + "\n";
    s += "OpenSubdiv " + std::to_string(OPENSUBDIV_VERSION_MAJOR) + "." + std::to_string(OPENSUBDIV_VERSION_MINOR) +
         "." + std::to_string(OPENSUBDIV_VERSION_PATCH) + "\n";
    s += std::string("oneTBB ") + TBB_runtime_version() + "\n";
    return s;
}

}  // namespace mirage
