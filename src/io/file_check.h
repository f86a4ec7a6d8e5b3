// io/file_check.h — why a path given as a file to read cannot be read (private).
//
// Why: a plain "is it a regular file?" test turns every problem into "file not found": a
// directory, a FIFO (reading one blocks until something writes to it), a symbolic-link loop,
// a file without read permission. Every reader of outside files (sequence.yaml, frame PNGs,
// groundtruth.csv, hand and object models) asks here first, so each problem gets its own
// message naming the path.
#pragma once

#include <string>

#include "hotrack/status.h"

namespace hotrack::internal {

/// ok when `path` (symbolic links followed) is a regular file this process may read. Else:
///   kNotFound: "<path>: <what> not found" (nothing there, or a dangling symbolic link: "…
///              not found (a symbolic link to a missing file)");
///   kIoError:  "<path>: is a directory, not a[n] <what>", "<path>: is a FIFO (named pipe), not a
///              regular file", "… is a socket / a device …", "<path>: symbolic link loop (too many
///              levels of symbolic links)", "<path>: permission denied", or the system's reason.
/// `what` names the kind of file, e.g. "hand model file", or just "file".
Status checkReadableFile(const std::string& path, const std::string& what);

/// Whether anything (a file, a folder, a link even if dangling) is at `path`: the test for
/// "is this optional file given?", after which checkReadableFile says whether it is usable.
bool pathExists(const std::string& path);

}  // namespace hotrack::internal
