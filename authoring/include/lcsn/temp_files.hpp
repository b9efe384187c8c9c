// Temporary files of the all-or-nothing writers (write_image, write_pack, save_asset): each is tracked
// from its creation until it is renamed or removed, so that an interrupted process (Ctrl-C during a
// long render or fit, a SIGTERM) leaves none behind. docs/reliability.md, "Faults".
#pragma once

#include <string>

namespace lcsn {

// Tracks / stops tracking a file to remove on interruption. Thread-safe; at most 64 files and folders at
// once (more are not tracked). Paths over 4095 bytes are not tracked.
void track_temp_file(const std::string& path);
void untrack_temp_file(const std::string& path);

// Tracks / stops tracking a staging folder (`lcsn fit --report`'s `.NAME.tmp-PID-N`): on interruption
// the files in it are removed, then the folder (after every tracked file). Its files only: a folder in
// it stays, and so does the staging folder then.
void track_temp_dir(const std::string& path);
void untrack_temp_dir(const std::string& path);

// Creates a new, empty, uniquely named file "<stem>.tmp-<pid>-<n><ext>" (the real extension kept last:
// OpenImageIO picks the format from it) and returns its name, tracked. It is tracked before it is
// created, so that an interruption between the two cannot leave it behind. Throws std::runtime_error
// "cannot write PATH: ..." when no such file can be created.
std::string create_temp_file(const std::string& path, const std::string& stem, const std::string& ext);
// Installs handlers for SIGINT, SIGTERM and SIGHUP that remove every tracked file, then die of the
// signal with its default action (so the exit status still says "interrupted"). For a program's
// main(); async-signal-safe (open, getdents64, unlinkat, rmdir, close).
void remove_temp_files_on_interrupt();

}  // namespace lcsn
