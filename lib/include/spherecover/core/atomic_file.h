// Copyright 2026 The spherecover Authors.
/// \file
/// Output files that are never left truncated (issue 6: "an interrupted or
/// failed run never leaves a truncated file").
#ifndef SPHERECOVER_CORE_ATOMIC_FILE_H_
#define SPHERECOVER_CORE_ATOMIC_FILE_H_

#include <string>
#include <string_view>

namespace spherecover {

/// What WriteFileAtomically did.
enum class AtomicWriteResult {
  kWritten,  ///< `path` now holds the text.
  kExists,   ///< `replace` was false and `path` exists; nothing was changed.
};

/// Writes `text` to `path` so that `path` holds either its old content or
/// all of `text`, whatever happens to the process meanwhile.
///
/// The text goes to a temporary file in the same directory
/// (".<name>.tmp.<pid>.<random>", created exclusively, so concurrent writers
/// never share one), is flushed to disk (fsync), and is then renamed over
/// `path`; the directory is flushed after. With `replace` false the
/// temporary file is hard-linked to `path` instead, which fails, leaving
/// any existing file alone, when `path` exists (also when another process
/// created it after the caller checked); a file system without hard links
/// falls back to a check and a rename. A failed write removes its temporary
/// file; temporary files that killed writers left behind (their pid is gone)
/// are removed.
///
/// A signal that ends the process during the write (SIGINT, SIGTERM,
/// SIGHUP, SIGXFSZ) removes the temporary file first: on its first call this
/// function installs a handler for each of these signals whose disposition
/// is still the default, which removes the temporary files being written and
/// then re-raises the signal with the default disposition, so the process
/// still ends by that signal. Handlers the program installed, and ignored
/// signals, are left alone. SIGKILL cannot be caught; its temporary file is
/// removed by the next write to the same target.
///
/// Throws std::system_error (with the errno of the failing call) when the
/// file cannot be written: a missing directory, no permission, a full disk.
AtomicWriteResult WriteFileAtomically(const std::string& path, std::string_view text, bool replace);

}  // namespace spherecover

#endif  // SPHERECOVER_CORE_ATOMIC_FILE_H_
