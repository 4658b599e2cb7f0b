#pragma once

// The JSON object a program prints on its last line (`--json` in reloki
// and reloki-station), for tests that run the real binaries.

#include <QJsonDocument>
#include <QJsonObject>
#include <QJsonParseError>
#include <QString>
#include <QStringList>
#include <QtGlobal>

namespace reloki::test {

/// The last line of `out` as a JSON object; an empty one (and a warning
/// naming the line) when it is not one.
inline QJsonObject lastLineJson(const QString &out)
{
    const QStringList lines = out.trimmed().split(QLatin1Char('\n'));
    QJsonParseError error;
    const QJsonDocument document = QJsonDocument::fromJson(lines.constLast().toUtf8(), &error);
    if (error.error != QJsonParseError::NoError || !document.isObject()) {
        qWarning("not a JSON object (%s): %s", qPrintable(error.errorString()), qPrintable(lines.constLast()));
        return {};
    }
    return document.object();
}

} // namespace reloki::test
