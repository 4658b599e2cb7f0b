#pragma once

#include "OutputFile.h"

#include <QByteArray>
#include <QString>

namespace reloki {

/// writeWholeFile (model/OutputFile.h) for Qt callers: the file whole or
/// not at all. Empty on success, else the error naming the file and the
/// cause ("the disk is full").
inline QString saveWholeFile(const QString &path, const QByteArray &bytes, const OutputRules &rules = {})
{
    const std::optional<Error> error = writeWholeFile(
        path.toStdString(), std::string_view(bytes.constData(), static_cast<std::size_t>(bytes.size())), rules);
    return error ? QString::fromStdString(error->message) : QString();
}

} // namespace reloki
