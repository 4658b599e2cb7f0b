#pragma once

// Every file the station writes (CSV, MCAP, JSON, tables, layouts, PNGs)
// goes through OutputFile, so no output ever destroys data (docs/cli.md
// "Outputs"): an output that is one of the command's inputs is refused
// before anything is touched; a character device or FIFO the user named is
// written into (`--csv /dev/null`, `/dev/stdout`), never replaced; a block
// device, socket or folder is refused; a regular file is written to a
// temporary file beside it, flushed, synced and renamed into place only
// when complete, so a full disk or a killed process leaves the old file (or
// none), never a partial one. Plain POSIX, no Qt.

#include "Result.h"

#include <memory>
#include <optional>
#include <ostream>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace reloki {

/// What a command allows for one output.
struct OutputRules {
    /// The files the command reads: the output may be none of them (same
    /// device and inode, so symlinks and hard links are seen through).
    std::vector<std::string> inputs;
    /// Names the output may not take even where no file is there yet, each
    /// with the input it belongs to: a recording's "-wal", "-shm" and
    /// "-journal", which SQLite would read as part of it.
    std::vector<std::pair<std::string, std::string>> companions;
    /// False: an existing regular file is refused with `existsHint` (the
    /// commands that replace only with --force).
    bool replaceExisting = true;
    std::string existsHint = "--force replaces it";
    /// "-" means standard output.
    bool dashIsStdout = false;

    /// `path` among the inputs, and its companions: an output named like a
    /// recording's log would corrupt the recording.
    void addInput(const std::string &path);
};

/// A reason for errno in a user's words ("the disk is full").
std::string describeWriteErrno(int error);

/// What `path` names when it is there but is not a regular file ("a
/// folder", "a character device", "a block device", "a FIFO (named pipe)",
/// "a socket"), following symlinks; nullopt for a regular file or nothing.
std::optional<std::string> nonRegularFileKind(const std::string &path);

/// The input that writing `path` would destroy, if any: one of
/// `rules.inputs` (same device and inode), or the input one of
/// `rules.companions` belongs to (same folder and name).
std::optional<std::string> inputAt(const std::string &path, const OutputRules &rules);

/// The refusal for writing `path` under `rules`, or nullopt when it may be
/// written: for outputs another writer creates (SQLite recordings), which
/// check first and then write themselves.
std::optional<Error> checkOutputPath(const std::string &path, const OutputRules &rules);

/// One output being written. Writes are buffered; any write, sync, close or
/// rename error is kept and reported by commit(), naming the file and the
/// cause. Destroyed without a successful commit(), it removes its
/// temporary file and leaves the target as it was.
class OutputFile {
public:
    static Result<OutputFile> open(const std::string &path, const OutputRules &rules = {});

    OutputFile(OutputFile &&other) noexcept;
    OutputFile &operator=(OutputFile &&other) noexcept;
    OutputFile(const OutputFile &) = delete;
    OutputFile &operator=(const OutputFile &) = delete;
    ~OutputFile();

    void write(std::string_view bytes);
    /// The same writes as a stream, for code that formats into one.
    std::ostream &stream();

    /// Flushes and, for a file, syncs it and renames it into place.
    /// Nullopt on success; else the error (and nothing is left behind).
    std::optional<Error> commit();

    /// The path as the user gave it ("-" for standard output).
    const std::string &path() const;
    /// Writes go straight to standard output, a device or a FIFO (there
    /// is no file to put in place, and a failure cannot be undone).
    bool isStream() const;
    bool toStdout() const;

private:
    struct State;
    explicit OutputFile(std::unique_ptr<State> state);
    std::unique_ptr<State> m_state;
};

/// Writes `bytes` to `path` as an OutputFile under `rules`: whole or not
/// at all, naming the file and the cause. Nullopt on success.
std::optional<Error> writeWholeFile(const std::string &path, std::string_view bytes, const OutputRules &rules = {});

} // namespace reloki
