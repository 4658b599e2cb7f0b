#include "CliCommon.h"

#include <cstdio>

namespace reloki::cli {

void printError(const QString &command, const QString &message)
{
    const QByteArray text = (QStringLiteral("reloki ") + command + QStringLiteral(": ") + message).toLocal8Bit();
    std::fprintf(stderr, "%s\n", text.constData());
}

QString commandHelp(const QCommandLineParser &parser, const QString &command)
{
    QString text = parser.helpText();
    const qsizetype end = text.indexOf(QLatin1Char('\n'));
    const QString usage = QStringLiteral("Usage: reloki ") + command + QStringLiteral(" [options]");
    return end < 0 ? usage : usage + text.mid(end);
}

} // namespace reloki::cli
