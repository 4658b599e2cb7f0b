#include "CliCommon.h"

#include <cstdio>

namespace reloki::cli {

void printError(const QString &command, const QString &message)
{
    const QByteArray text = (QStringLiteral("reloki ") + command + QStringLiteral(": ") + message).toLocal8Bit();
    std::fprintf(stderr, "%s\n", text.constData());
}

} // namespace reloki::cli
