#include "StationOptions.h"

#include <QCommandLineOption>
#include <QCommandLineParser>
#include <QCoreApplication>
#include <QFileInfo>

#include <cmath>

namespace reloki {

namespace {

// Long enough for any scripted session, short enough that a typo such as a
// value in milliseconds is caught.
constexpr double kMaxQuitAfterS = 24.0 * 3600.0;

QString tr(const char *text)
{
    return QCoreApplication::translate("reloki::StationOptions", text);
}

} // namespace

StationOptions::Parsed StationOptions::parse(const QStringList &arguments)
{
    QCommandLineParser parser;
    parser.setApplicationDescription(
        tr("Ground station for ReLoki UWB relative-localisation boards. With no --port it runs on the "
           "built-in simulated board set."));
    const QCommandLineOption helpOption = parser.addHelpOption();
    const QCommandLineOption versionOption = parser.addVersionOption();
    const QCommandLineOption simulateOption(QStringLiteral("simulate"),
                                            tr("Run on the simulated board set (the default without --port)."));
    const QCommandLineOption portOption(QStringLiteral("port"),
                                        tr("Serial port of a board; repeat for several boards."),
                                        QStringLiteral("PORT"));
    const QCommandLineOption layoutOption(QStringLiteral("layout"),
                                          tr("Start with the window layout saved in FILE (File > Save layout) "
                                             "instead of the remembered one."),
                                          QStringLiteral("FILE"));
    const QCommandLineOption screenshotOption(
        QStringLiteral("screenshot"),
        tr("When --quit-after expires (default %1 s), save the whole window as a PNG to FILE, then exit. "
           "Such runs neither restore nor save the remembered layout.")
            .arg(kDefaultScreenshotDelayS),
        QStringLiteral("FILE"));
    const QCommandLineOption quitAfterOption(QStringLiteral("quit-after"), tr("Quit after S seconds."),
                                             QStringLiteral("S"));
    parser.addOptions({simulateOption, portOption, layoutOption, screenshotOption, quitAfterOption});

    Parsed result;
    const auto fail = [&result](const QString &message) {
        result.action = Action::Fail;
        result.text = message;
        return result;
    };

    if (!parser.parse(arguments))
        return fail(parser.errorText());
    if (parser.isSet(helpOption)) {
        result.action = Action::ShowHelp;
        result.text = parser.helpText();
        return result;
    }
    if (parser.isSet(versionOption)) {
        result.action = Action::ShowVersion;
        result.text = QCoreApplication::applicationName() + QLatin1Char(' ') + QCoreApplication::applicationVersion();
        return result;
    }
    if (!parser.positionalArguments().isEmpty())
        return fail(tr("Unexpected argument: %1").arg(parser.positionalArguments().constFirst()));

    StationOptions &options = result.options;
    options.simulate = parser.isSet(simulateOption);

    for (const QString &port : parser.values(portOption)) {
        if (port.trimmed().isEmpty())
            return fail(tr("--port needs a port name, e.g. /dev/ttyACM0"));
        if (options.ports.contains(port))
            return fail(tr("Port %1 is given twice").arg(port));
        options.ports.append(port);
    }

    if (parser.isSet(layoutOption)) {
        options.layoutFile = parser.value(layoutOption);
        const QFileInfo info(options.layoutFile);
        if (!info.exists())
            return fail(tr("Layout file %1 does not exist").arg(options.layoutFile));
        if (!info.isFile() || !info.isReadable())
            return fail(tr("Layout file %1 is not a readable file").arg(options.layoutFile));
    }

    if (parser.isSet(quitAfterOption)) {
        bool ok = false;
        const QString text = parser.value(quitAfterOption);
        const double seconds = text.toDouble(&ok);
        if (!ok || !std::isfinite(seconds) || seconds <= 0.0 || seconds > kMaxQuitAfterS)
            return fail(tr("--quit-after expects seconds between 0 and %1, got \"%2\"").arg(kMaxQuitAfterS).arg(text));
        options.quitAfterSeconds = seconds;
    }

    if (parser.isSet(screenshotOption)) {
        options.screenshotFile = parser.value(screenshotOption);
        if (options.screenshotFile.isEmpty())
            return fail(tr("--screenshot needs a file name"));
        if (!options.quitAfterSeconds)
            options.quitAfterSeconds = kDefaultScreenshotDelayS;
    }
    return result;
}

} // namespace reloki
