#pragma once

#include "CliCommon.h"
#include "OutputFile.h"
#include "SessionReader.h"

#include <QString>
#include <QStringList>

#include <memory>
#include <optional>
#include <string_view>
#include <variant>

class QCommandLineParser;

namespace reloki {
class ReplayClock;
}

namespace reloki::cli {

// What the session commands (info, export, replay, covmap, correction) share.

/// The command's one FILE.db argument, checked to name a readable file,
/// into `recording`, for a command's table; else the refusal (a usage
/// error, exit 2).
OptionCheck readRecordingArgument(const QCommandLineParser &parser, QString &recording);

/// Opens the recording and checks the whole file; on a problem reports it
/// (naming the file) and returns it.
/// `verbose`: every problem of a damaged file follows, one a line (else
/// only the one-line error, which says that --verbose lists them).
Result<std::unique_ptr<SessionReader>> openIntactRecording(const QString &path, const QString &command,
                                                           bool verbose = false);

/// openIntactRecording, then the clock that replays it (the commands that
/// run a recording through the pipeline); on a problem reports it and
/// returns nullptr.
std::unique_ptr<ReplayClock> openReplayClock(const QString &path, const QString &command, bool verbose = false);

/// A CSV output, an OutputFile (written whole or not at all; "-" is
/// stdout) that is none of `inputs`.
class CsvOutput {
public:
    /// Nullopt when ready; else the refusal is reported as refuseOutput()
    /// does and the exit status returned.
    std::optional<int> open(const QString &command, const QString &option, const QString &path,
                            const QStringList &inputs);
    void writeLine(std::string_view line);
    /// Puts the file in place; nullopt on success, else what failed.
    std::optional<QString> commit();
    bool toStdout() const { return m_file && m_file->toStdout(); }
    const QString &path() const { return m_path; }

private:
    QString m_path;
    std::optional<reloki::OutputFile> m_file;
};

} // namespace reloki::cli
