// Whole-file writes that a reader never sees half done: the SVGs, summaries and CSVs the project writes.
#pragma once

#include <string>
#include <string_view>

#include "dtrrt/expected.hpp"

namespace dtrrt {

/// Replaces the file at `path` with `contents`, so that anyone opening `path` sees either its old content or
/// the new one, whole, even if this process is killed or the machine loses power meanwhile.
///
/// How: the bytes go to `path.tmp.<pid>.<n>` in the same directory (rename is atomic only within one file
/// system), which is fsync'ed and then renamed over `path`; then the directory is fsync'ed so that the new
/// name survives a power cut too. A file that replaces an existing one keeps that file's permission bits.
///
/// On failure `path` is untouched, the temporary file is removed, and the error names the path, the step
/// and the OS error ("cannot write out/a.svg: write out/a.svg.tmp.41.0: No space left on device"). The
/// parent directory must exist.
Expected<void> writeFileAtomically(const std::string& path, std::string_view contents);

/// A node's summary on exit: one line of JSON, whole or not at all (scripts and tests parse it as soon as
/// they see it), in a directory made first if needed. Does nothing for an empty path.
Expected<void> writeSummaryFile(const std::string& path, const std::string& json);

}  // namespace dtrrt
