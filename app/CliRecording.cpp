#include "CliRecording.h"

namespace reloki::cli {

void printRefusal(const QString &command, const RecordingRefusal &refusal)
{
    printError(command, refusal.overwriteWouldReplace ? refusal.problem + QStringLiteral(" (--force replaces it)")
                                                      : refusal.problem);
}

} // namespace reloki::cli
