#include "CliRecording.h"

namespace reloki::cli {

std::optional<int> RecordingFileOptions::read(const QCommandLineParser &parser, const QString &command, QString &path,
                                              bool &replace) const
{
    if (!parser.isSet(output) || parser.value(output).trimmed().isEmpty())
        return usageError(command, QStringLiteral("--output FILE.db is required"));
    path = parser.value(output);
    replace = parser.isSet(force);
    return std::nullopt;
}

void printRefusal(const QString &command, const RecordingRefusal &refusal)
{
    printError(command, refusal.overwriteWouldReplace ? refusal.problem + QStringLiteral(" (--force replaces it)")
                                                      : refusal.problem);
}

} // namespace reloki::cli
