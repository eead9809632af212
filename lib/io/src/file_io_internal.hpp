#pragma once
// Internal to cablelash::io: the temporary-file steps of OutputSet, and the list of files
// a signal must clean up.
//
// Temporaries and backups have recognisable names beside their target,
// ".NAME.cablelash.tmp-PID-HEX" and ".NAME.cablelash.old-PID-HEX", so that a run killed
// by SIGKILL leaves something a user can place, and the next run writing NAME removes
// those whose process is gone.
#include <string>
#include <string_view>

namespace cablelash {

/// Writes `contents` to `path` whole or not at all: an OutputSet of one file. Internal:
/// commands declare their outputs in one OutputSet.
void write_file_atomically(const std::string& path, std::string_view contents);

}  // namespace cablelash

namespace cablelash::detail {

/// A slot in the signal cleanup list (see pending_*): what a SIGINT/SIGTERM/SIGHUP/SIGPIPE
/// handler undoes before the process exits 128 + signal.
using PendingSlot = int;
inline constexpr PendingSlot kNoSlot = -1;

/// Writes `contents` to a new temporary file beside `path`, flushed to disk, and returns
/// its name; the temporary is in the cleanup list under `slot` (kNoSlot: not listed).
/// `mode` is the permission bits it gets. On failure removes it and throws OutputError
/// naming `path`.
[[nodiscard]] std::string write_temporary_beside(const std::string& path, std::string_view contents,
                                                 PendingSlot slot, unsigned mode = 0644);

/// The same with the contents of the open file `source_fd` from its start (pread, 1 MiB
/// at a time).
[[nodiscard]] std::string write_temporary_beside(const std::string& path, int source_fd, PendingSlot slot,
                                                 unsigned mode = 0644);

/// Copies the whole of the open file `source_fd` (from offset 0, pread) to `fd`; throws
/// OutputError naming `name` on failure.
void copy_all(int source_fd, int fd, const std::string& name);

/// Writes all of `contents` to `fd` (retrying short writes and EINTR); throws OutputError
/// naming `name` on failure.
void write_all(int fd, std::string_view contents, const std::string& name);

/// A hard link (or, where links are not possible, a copy) of the existing file `path`
/// beside it, to restore it from; returns its name. Throws OutputError naming `path`.
[[nodiscard]] std::string backup_beside(const std::string& path);

/// Removes the temporaries and backups of `path` (names as above) left by processes that
/// no longer exist. Best effort: never throws.
void remove_stale_temporaries(const std::string& path) noexcept;

// The cleanup list: a fixed table that an async-signal-safe handler walks.
/// Claims a slot for target `path` (kNoSlot if the table is full: then no cleanup on signals).
[[nodiscard]] PendingSlot pending_claim(const std::string& path) noexcept;
/// The temporary of the slot exists (or is being created): a signal removes it.
void pending_temporary(PendingSlot slot, const std::string& tmp) noexcept;
/// The target was linked to `backup`: a signal removes the backup and the temporary.
void pending_backup(PendingSlot slot, const std::string& backup) noexcept;
/// The temporary was renamed onto the target: a signal puts the backup back (or removes
/// the target if there was none).
void pending_renamed(PendingSlot slot) noexcept;
/// The folder `path` of the slot was made by the set: a signal removes it again (after
/// the files in it, which are in later slots).
void pending_folder(PendingSlot slot) noexcept;
/// The set is committed: a signal only removes a backup still there.
void pending_committed(PendingSlot slot) noexcept;
/// The slot is free again.
void pending_release(PendingSlot slot) noexcept;

}  // namespace cablelash::detail
