// hotrack/version.h — the library version, defined once; CMake reads it from here.
#pragma once

#include <string>

#include "hotrack/export.h"

#define HOTRACK_VERSION_MAJOR 0
#define HOTRACK_VERSION_MINOR 3
#define HOTRACK_VERSION_PATCH 0
#define HOTRACK_VERSION_STRING "0.3.0"

// Every public name lives in an inline namespace named after the ABI version, so that a
// program compiled against one ABI's headers and linked against another's library fails at
// link time instead of misbehaving at run time. The ABI version is the major version from 1.0
// on; before 1.0 every minor version may break the ABI, so it is "0_MINOR" (docs/api.md,
// "Version"), as is the SONAME (libhotrack.so.0.3).
#define HOTRACK_ABI_NAMESPACE v0_3

namespace hotrack {
inline namespace HOTRACK_ABI_NAMESPACE {

/// The version of the library that is linked, "MAJOR.MINOR.PATCH". Compare with
/// HOTRACK_VERSION_STRING (the headers you compiled against) to detect a mismatch.
HOTRACK_EXPORT std::string versionString();

}  // namespace HOTRACK_ABI_NAMESPACE
}  // namespace hotrack
