#include "hotrack/version.h"

namespace hotrack {
inline namespace HOTRACK_ABI_NAMESPACE {

std::string versionString() { return HOTRACK_VERSION_STRING; }

}  // namespace HOTRACK_ABI_NAMESPACE
}  // namespace hotrack
